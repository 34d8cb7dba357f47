# FindSDPA: SDPA 7's callable library (Debian libsdpa-dev: /usr/include/sdpa_call.h and a static
# /usr/lib/libsdpa.a). Defines SDPA_FOUND, SDPA_VERSION and the imported target SDPA::sdpa, which
# carries what libsdpa.a calls: MUMPS (sequential, the shared library Ipopt uses too), LAPACK,
# BLAS and pthreads.
find_path(SDPA_INCLUDE_DIR sdpa_call.h)
find_library(SDPA_LIBRARY NAMES libsdpa.a sdpa)
find_library(SDPA_MUMPS_LIBRARY NAMES dmumps_seq dmumps_seq-5.5)
find_file(SDPA_MAKE_INC make.inc PATHS /usr/share/sdpa /usr/local/share/sdpa NO_DEFAULT_PATH)
if(SDPA_MAKE_INC)
  file(STRINGS ${SDPA_MAKE_INC} _sdpa_version REGEX "^VERSION *=")
  string(REGEX REPLACE "^VERSION *= *" "" SDPA_VERSION "${_sdpa_version}")
endif()
include(CMakeFindDependencyMacro)
find_package(LAPACK QUIET)
find_package(Threads QUIET)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SDPA REQUIRED_VARS SDPA_LIBRARY SDPA_INCLUDE_DIR SDPA_MUMPS_LIBRARY LAPACK_FOUND
                                  Threads_FOUND VERSION_VAR SDPA_VERSION)
if(SDPA_FOUND AND NOT TARGET SDPA::sdpa)
  add_library(SDPA::sdpa UNKNOWN IMPORTED)
  set_target_properties(SDPA::sdpa PROPERTIES IMPORTED_LOCATION ${SDPA_LIBRARY}
                        INTERFACE_INCLUDE_DIRECTORIES ${SDPA_INCLUDE_DIR})
  target_link_libraries(SDPA::sdpa INTERFACE ${SDPA_MUMPS_LIBRARY} LAPACK::LAPACK Threads::Threads)
endif()
mark_as_advanced(SDPA_INCLUDE_DIR SDPA_LIBRARY SDPA_MUMPS_LIBRARY SDPA_MAKE_INC)
