# concord::core — the domain: agents, graphs, faults, laws, network, metrics, scenarios.
file(GLOB_RECURSE CONCORD_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(concord_core STATIC ${CONCORD_CORE_SOURCES})
add_library(concord::core ALIAS concord_core)
target_include_directories(concord_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(concord_core PUBLIC concord::solvers Eigen3::Eigen yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)
