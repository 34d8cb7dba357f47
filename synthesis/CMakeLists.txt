# concord::synthesis — design of P_i, K_i, Gamma_i per agent and per network.
concord_add_library(synthesis)
target_link_libraries(concord_synthesis PUBLIC concord::core fmt::fmt)
