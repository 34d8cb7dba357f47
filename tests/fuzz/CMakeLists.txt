# libFuzzer harnesses (CONCORD_FUZZ=ON, clang only; scripts/fuzz.sh drives them). concord::core,
# the spec reader and the harnesses are compiled with CONCORD_FUZZ_COMPILE_FLAGS (cmake/fuzz.cmake:
# coverage feedback and sanitizers, or source-based coverage); each harness links libFuzzer's main.
# What the loaders run: lib/scenario, lib/model, lib/laws. lib/network and lib/theorem1 (the
# simulation and the analysis, which no loader calls) and the layers the loaders reach only for
# name lists and error types (solvers, synthesis) are built unoptimised without debug info: a
# cold fuzz build of minutes, not of half an hour (cmake/fuzz.cmake).
file(GLOB_RECURSE fuzzed CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/scenario/*.cpp
     ${PROJECT_SOURCE_DIR}/lib/model/*.cpp ${PROJECT_SOURCE_DIR}/lib/laws/*.cpp)
file(GLOB_RECURSE plain CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/network/*.cpp ${PROJECT_SOURCE_DIR}/lib/theorem1/*.cpp)
set_source_files_properties(${fuzzed} DIRECTORY ${PROJECT_SOURCE_DIR}/lib PROPERTIES COMPILE_OPTIONS "${CONCORD_FUZZ_COMPILE_FLAGS}")
set_source_files_properties(${plain} DIRECTORY ${PROJECT_SOURCE_DIR}/lib PROPERTIES COMPILE_OPTIONS "-O0;-g0")
target_compile_options(concord_solvers PRIVATE -O0 -g0)
target_compile_options(concord_synthesis PRIVATE -O0 -g0)
function(concord_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE CONCORD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(fuzz_${name} PRIVATE ${CONCORD_FUZZ_COMPILE_FLAGS})
  target_link_options(fuzz_${name} PRIVATE ${CONCORD_FUZZ_LINK_FLAGS})
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

concord_fuzzer(scenario)
target_link_libraries(fuzz_scenario PRIVATE concord::core)
concord_fuzzer(gains)
target_link_libraries(fuzz_gains PRIVATE concord::core)
concord_fuzzer(set)
target_link_libraries(fuzz_set PRIVATE concord::core)
# The spec reader alone (not all of concord::studies: it needs only lib and synthesis). It calls
# synthesis only for its name lists and capability table, so the Release build's archive may
# stand in for a second build of the layer (CONCORD_FUZZ_SYNTHESIS_ARCHIVE, as scripts/run.sh
# passes it): its objects resolve against this build's instrumented core, linked after it.
set(CONCORD_FUZZ_SYNTHESIS_ARCHIVE "" CACHE FILEPATH "A prebuilt libconcord_synthesis.a for fuzz_sweep_spec (empty: build it)")
concord_fuzzer(sweep_spec ${PROJECT_SOURCE_DIR}/studies/sweep/spec.cpp)
if(CONCORD_FUZZ_SYNTHESIS_ARCHIVE)
  target_link_libraries(fuzz_sweep_spec PRIVATE ${CONCORD_FUZZ_SYNTHESIS_ARCHIVE} concord::core)
else()
  target_link_libraries(fuzz_sweep_spec PRIVATE concord::synthesis)
endif()
add_custom_target(fuzzers DEPENDS fuzz_scenario fuzz_gains fuzz_set fuzz_sweep_spec)
