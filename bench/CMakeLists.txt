# Benchmarks print figures; they are not tests.
file(GLOB CONCORD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${CONCORD_BENCH_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(${stem} ${src})
  target_link_libraries(${stem} PRIVATE concord::studies)
  target_compile_definitions(${stem} PRIVATE CONCORD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            CONCORD_BINARY="$<TARGET_FILE:concord>")
endforeach()
