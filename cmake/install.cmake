# cmake --install BUILD --prefix PREFIX: the four static archives, their headers, the concord
# executable, data/ and the CMake package that find_package(concord) reads (docs/api.md):
#   PREFIX/include/concord/<source path>.h   (#include "lib/laws/registry.h")
#   PREFIX/lib/libconcord_{solvers,core,synthesis,studies}.a
#   PREFIX/lib/cmake/concord/                (concord-config.cmake, targets, version)
#   PREFIX/bin/concord
#   PREFIX/share/concord/data/               (what an installed concord reads, SourceDir())
include(CMakePackageConfigHelpers)

set(CONCORD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/concord)
set(CONCORD_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/concord)

install(TARGETS concord_solvers concord_core concord_synthesis concord_studies
  EXPORT concord-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/concord)
install(TARGETS concord RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CONCORD_INSTALL_DATADIR}/data)

install(EXPORT concord-targets NAMESPACE concord:: DESTINATION ${CONCORD_INSTALL_CMAKEDIR})

# What the configuration of this build found, for the package's find_dependency calls.
set(CONCORD_PACKAGE_WITH_MPI ${MPI_CXX_FOUND})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/concord-config.cmake.in
  ${PROJECT_BINARY_DIR}/concord-config.cmake
  INSTALL_DESTINATION ${CONCORD_INSTALL_CMAKEDIR}
  PATH_VARS CONCORD_INSTALL_DATADIR)
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/concord-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/concord-config.cmake ${PROJECT_BINARY_DIR}/concord-config-version.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindSDPA.cmake
  DESTINATION ${CONCORD_INSTALL_CMAKEDIR})
