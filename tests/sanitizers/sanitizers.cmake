# The run-time options of a CONCORD_SANITIZE build's tests (docs/reliability.md "Sanitizers"),
# the same for scripts/run.sh test and for a developer running ctest in that build.
#
# AddressSanitizer and LeakSanitizer write their reports to files under
# ${CONCORD_SANITIZER_REPORTS} instead of stderr: many tests run concord as a child process and
# judge only its exit code or part of its output, so a report printed by a child could pass
# unseen. (UBSan's reports still go to stderr: GCC 12's combined runtime ignores log_path for them.) The fixture sanitizer_reports clears
# that folder before the tests (sanitizer_reports_reset) and fails after them if any report was
# written, printing each (sanitizer_reports_check); ctest adds both to any selection (-R, -L).
# A report also ends its process with exit code 86, never one of concord's own (0-3).
set(CONCORD_SANITIZER_REPORTS ${PROJECT_BINARY_DIR}/sanitizer-reports)
set(CONCORD_SANITIZER_DIR ${CMAKE_CURRENT_LIST_DIR})
set(CONCORD_ASAN_OPTIONS "detect_leaks=1:halt_on_error=1:exitcode=86:log_path=${CONCORD_SANITIZER_REPORTS}/asan")
# The ranks that mpirun starts get the same options plus ASan's slow unwinder
# (fast_unwind_on_malloc=0), through Open MPI's mca_base_env_list: Open MPI's libraries have no
# frame pointers, so the fast unwinder stops inside them and their leaks would have stacks that no
# suppression of lsan.supp can name. Only there: the slow unwinder costs every allocation.
set(CONCORD_SANITIZER_ENVIRONMENT
  "ASAN_OPTIONS=${CONCORD_ASAN_OPTIONS}"
  "LSAN_OPTIONS=suppressions=${CONCORD_SANITIZER_DIR}/lsan.supp:print_suppressions=0"
  "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=86"
  "OMPI_MCA_mca_base_env_list=ASAN_OPTIONS=${CONCORD_ASAN_OPTIONS}:fast_unwind_on_malloc=0")

add_test(NAME sanitizer_reports_reset
  COMMAND ${CMAKE_COMMAND} -DREPORTS=${CONCORD_SANITIZER_REPORTS} -DMODE=reset
          -P ${CONCORD_SANITIZER_DIR}/reports.cmake)
add_test(NAME sanitizer_reports_check
  COMMAND ${CMAKE_COMMAND} -DREPORTS=${CONCORD_SANITIZER_REPORTS} -DMODE=check
          -P ${CONCORD_SANITIZER_DIR}/reports.cmake)
set_tests_properties(sanitizer_reports_reset PROPERTIES FIXTURES_SETUP sanitizer_reports LABELS sanitizer)
set_tests_properties(sanitizer_reports_check PROPERTIES FIXTURES_CLEANUP sanitizer_reports LABELS sanitizer)

# concord_sanitize_test(NAME): the options above for test NAME, inside the fixture.
function(concord_sanitize_test name)
  set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT ${CONCORD_SANITIZER_ENVIRONMENT})
  set_property(TEST ${name} APPEND PROPERTY FIXTURES_REQUIRED sanitizer_reports)
endfunction()

# The canary: the machinery above, checked (canary.cpp, canary.cmake).
add_executable(sanitizer_canary ${CONCORD_SANITIZER_DIR}/canary.cpp)
add_test(NAME sanitizer_canary
  COMMAND ${CMAKE_COMMAND} -DCANARY=$<TARGET_FILE:sanitizer_canary>
          -DREPORTS=${PROJECT_BINARY_DIR}/sanitizer-canary -DSUITE_REPORTS=${CONCORD_SANITIZER_REPORTS}
          -P ${CONCORD_SANITIZER_DIR}/canary.cmake)
set_tests_properties(sanitizer_canary PROPERTIES LABELS sanitizer TIMEOUT 60
  ENVIRONMENT "${CONCORD_SANITIZER_ENVIRONMENT}")
