# concord::solvers — generic numerics, no domain knowledge.
concord_add_library(solvers)
# The solver libraries are private (no header of solvers/ includes theirs); a consumer of the
# installed static archive still links them, so cmake/concord-config.cmake.in finds them.
target_link_libraries(concord_solvers
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunlinsolklu_shared SUNDIALS::sunlinsolspgmr_shared
          SUNDIALS::sunnonlinsolfixedpoint_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunmatrixsparse_shared
          NLopt::nlopt_cxx PkgConfig::IPOPT)

# linalg/ calls LAPACK (dgees, dtrsyl) through its Fortran symbols.
find_package(LAPACK REQUIRED)
target_link_libraries(concord_solvers PRIVATE LAPACK::LAPACK)

# SDPA 7 (Debian libsdpa-dev: a static libsdpa.a, built with -fPIC): the sdpa synthesis backend.
# Optional: without it solvers/sdp/sdpa.cpp compiles to "not built in" and --backend sdpa says so.
if(SDPA_FOUND)
  target_link_libraries(concord_solvers PRIVATE SDPA::sdpa)
  target_compile_definitions(concord_solvers PRIVATE CONCORD_HAVE_SDPA)
  # SDPA calls exit(0) when LAPACK fails inside it: every executable linking concord::solvers
  # sends exit to __wrap_exit (solvers/sdp/sdpa.cpp), which aborts the solve instead.
  target_link_options(concord_solvers INTERFACE "LINKER:--wrap=exit")
  message(STATUS "concord: SDPA ${SDPA_VERSION} (--backend sdpa)")
else()
  message(STATUS "concord: SDPA not found (libsdpa-dev): --backend sdpa is unavailable")
endif()
# verified/ decides definiteness in exact rationals: Boost.Multiprecision's gmp_rational, header
# only, over libgmp. Public (its header names the type) and by plain name, so that a consumer of
# the installed archive links -lgmp without a CMake package for GMP (Debian ships none).
find_library(CONCORD_GMP_LIBRARY gmp REQUIRED)
find_path(CONCORD_GMP_INCLUDE gmp.h REQUIRED)
target_link_libraries(concord_solvers PUBLIC gmp PRIVATE fmt::fmt)
