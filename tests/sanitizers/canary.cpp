// The sanitizer build's canary (tests/sanitizers/sanitizers.cmake, test sanitizer_canary): each
// mode commits one error the options of sanitizers.cmake must turn into a report file and exit
// code 86. If a sanitizer were off, its options mistyped or its report went nowhere, the test
// (canary.cmake) fails. No concord code: only the machinery is tested here.
#include <climits>
#include <cstdio>
#include <cstring>
#include <string>

namespace {

int Leak() {
  static int* volatile kept = nullptr;
  kept = new int[16];
  kept = nullptr;  // the only pointer is gone: LeakSanitizer reports it at exit
  return 0;
}

int HeapOverflow(int past) {
  int* volatile a = new int[4];
  const int v = a[4 + past];  // one element beyond the end (past = 0)
  delete[] a;
  return v;
}

int SignedOverflow(int x) {
  volatile int big = INT_MAX;
  return big + x;  // x = 1 overflows: undefined behaviour, no recovery
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "leak") return Leak();
  if (mode == "heap") return HeapOverflow(argc - 2);
  if (mode == "ubsan") return SignedOverflow(argc - 1);
  if (mode == "clean") return 0;
  std::fprintf(stderr, "usage: sanitizer_canary leak|heap|ubsan|clean\n");
  return 2;
}
