# CONCORD_FUZZ: the code the harnesses exercise (concord::core, the sweep-spec reader, the
# harnesses) carries libFuzzer's coverage feedback (-fsanitize=fuzzer-no-link) with
# AddressSanitizer and UndefinedBehaviorSanitizer, any UB report fatal so that libFuzzer records
# its input (tests/fuzz/CMakeLists.txt applies CONCORD_FUZZ_COMPILE_FLAGS). The numerical layers
# below and beside it (solvers, synthesis) are built plainly and unoptimised: the loaders only
# call their name lists, error types and small checks, and compiling Eigen-heavy numerics with
# optimisation and sanitizers would make the fuzz build several times longer. CONCORD_FUZZ_COVERAGE
# swaps the sanitizers for source-based coverage (an llvm-cov replay of a corpus).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CONCORD_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14; "
                      "found ${CMAKE_CXX_COMPILER_ID}")
endif()
# Line tables are enough for symbolised stack traces and cost a fraction of full debug info.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -gline-tables-only -DNDEBUG")
if(CONCORD_FUZZ_COVERAGE)
  # Unoptimised: the counts are what matters, and the build is shorter.
  set(CONCORD_FUZZ_COMPILE_FLAGS -O0 -fprofile-instr-generate -fcoverage-mapping)
  set(CONCORD_FUZZ_LINK_FLAGS -fsanitize=fuzzer -fprofile-instr-generate)
else()
  set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  set(CONCORD_FUZZ_COMPILE_FLAGS -fsanitize=fuzzer-no-link ${sanitizers})
  set(CONCORD_FUZZ_LINK_FLAGS -fsanitize=fuzzer ${sanitizers})
endif()
