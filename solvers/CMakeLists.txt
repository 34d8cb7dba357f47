# concord::solvers — generic numerics, no domain knowledge.
file(GLOB_RECURSE CONCORD_SOLVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(concord_solvers STATIC ${CONCORD_SOLVERS_SOURCES})
add_library(concord::solvers ALIAS concord_solvers)
target_include_directories(concord_solvers PUBLIC ${PROJECT_SOURCE_DIR})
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
