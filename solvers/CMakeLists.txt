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

# verified/ decides definiteness in exact rationals: Boost.Multiprecision's gmp_rational, header
# only, over libgmp. Public (its header names the type) and by plain name, so that a consumer of
# the installed archive links -lgmp without a CMake package for GMP (Debian ships none).
find_library(CONCORD_GMP_LIBRARY gmp REQUIRED)
find_path(CONCORD_GMP_INCLUDE gmp.h REQUIRED)
target_link_libraries(concord_solvers PUBLIC gmp PRIVATE fmt::fmt)
