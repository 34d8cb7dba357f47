# cmake -DBUILD=<concord build folder> -DPREFIX=<prefix> -P install_package.cmake
# The fixture of the install tests: a fresh prefix holding exactly what `cmake --install` puts
# there (copies only: the build must be complete, and ctest runs after it).
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD}" --prefix "${PREFIX}"
  RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD} --prefix ${PREFIX} failed (${result}):\n${out}${err}")
endif()
