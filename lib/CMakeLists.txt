# concord::core — the domain: agents, graphs, faults, laws, network, metrics, scenarios.
concord_add_library(core)
target_link_libraries(concord_core PUBLIC concord::solvers Eigen3::Eigen yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)
