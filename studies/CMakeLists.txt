# concord::studies — experiments, outputs, reports; cli/ holds the thin executable.
concord_add_library(studies EXCLUDE_REGEX "/cli/")
# MPI before Ipopt (reached through concord::synthesis) on every link line: Ipopt's sequential
# MUMPS exports dummy MPI symbols that must not shadow Open MPI's.
if(MPI_CXX_FOUND)
  target_link_libraries(concord_studies PUBLIC MPI::MPI_CXX)
endif()
target_link_libraries(concord_studies PUBLIC concord::synthesis nlohmann_json::nlohmann_json fmt::fmt)
# HDF5's C API writes trajectory.h5 (studies/common/trajectory_hdf5.cpp; no header of ours includes
# it). Only the C library, found by pkg-config (top-level CMakeLists.txt): FindHDF5's C component
# needs the C language enabled here and in every consumer, and its CXX component links
# libhdf5_cpp, whose static finalizer crashed at exit after a failed write.
target_link_libraries(concord_studies PRIVATE PkgConfig::CONCORD_HDF5)
# Only common.cpp sees the version, the source path and where data/ is installed relative to the
# executable (so the other objects do not depend on where the tree is checked out).
file(RELATIVE_PATH CONCORD_DATA_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/concord)
set_source_files_properties(common/common.cpp PROPERTIES COMPILE_DEFINITIONS
  "CONCORD_VERSION=\"${PROJECT_VERSION}\";CONCORD_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";CONCORD_DATA_FROM_BIN=\"${CONCORD_DATA_FROM_BIN}\"")
if(MPI_CXX_FOUND)
  target_compile_definitions(concord_studies PRIVATE CONCORD_HAVE_MPI=1)
endif()

add_executable(concord cli/main.cpp)
target_link_libraries(concord PRIVATE concord::studies CLI11::CLI11)
set_target_properties(concord PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
