# The run-time options of a CONCORD_SANITIZE build's tests (docs/reliability.md "Sanitizers"),
# the same for scripts/run.sh test and for a developer running ctest in that build.
#
# Every sanitizer writes its report to a file under ${CONCORD_SANITIZER_REPORTS} instead of
# stderr: many tests run concord as a child process and judge only its exit code or part of its
# output, so a report printed by a child could pass unseen. The fixture sanitizer_reports clears
# that folder before the tests (sanitizer_reports_reset) and fails after them if any report was
# written, printing each (sanitizer_reports_check); ctest adds both to any selection (-R, -L).
# A report also ends its process with exit code 86, never one of concord's own (0-3).
set(CONCORD_SANITIZER_REPORTS ${PROJECT_BINARY_DIR}/sanitizer-reports)
set(CONCORD_SANITIZER_DIR ${CMAKE_CURRENT_LIST_DIR})
set(CONCORD_SANITIZER_ENVIRONMENT
  "ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:exitcode=86:log_path=${CONCORD_SANITIZER_REPORTS}/asan"
  "LSAN_OPTIONS=suppressions=${CONCORD_SANITIZER_DIR}/lsan.supp:print_suppressions=0"
  "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=86:log_path=${CONCORD_SANITIZER_REPORTS}/ubsan")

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
