# concord::synthesis — design of P_i, K_i, Gamma_i (issue 3). An interface library until then.
add_library(concord_synthesis INTERFACE)
add_library(concord::synthesis ALIAS concord_synthesis)
target_link_libraries(concord_synthesis INTERFACE concord::core)
