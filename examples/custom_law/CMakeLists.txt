# A program outside concord's tree that adds its own control law to an installed concord:
#   cmake --install BUILD --prefix PREFIX                 (in concord's build)
#   cmake -S examples/custom_law -B build-example -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-example
#   build-example/custom_law PREFIX/share/concord/data/paper/scenario.yaml metrics.json law.k=2
cmake_minimum_required(VERSION 3.25)
project(concord_custom_law LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# concord::studies brings the layers below it (core, solvers, synthesis) and their dependencies.
find_package(concord 0.1 REQUIRED)

add_executable(custom_law custom_law.cpp)
target_link_libraries(custom_law PRIVATE concord::studies)
