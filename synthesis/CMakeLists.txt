# concord::synthesis — design of P_i, K_i, Gamma_i per agent and per network.
file(GLOB_RECURSE CONCORD_SYNTHESIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(concord_synthesis STATIC ${CONCORD_SYNTHESIS_SOURCES})
add_library(concord::synthesis ALIAS concord_synthesis)
target_include_directories(concord_synthesis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(concord_synthesis PUBLIC concord::core fmt::fmt)
