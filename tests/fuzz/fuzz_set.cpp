// The --set KEY=VALUE parser on arbitrary assignments, one per line, applied to the paper
// scenario (tests/fuzz/targets.h: RunSet).
#include "tests/fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  concord::fuzz::ExpectOnlyInputErrors("set", [&] { concord::fuzz::RunSet(text); });
  return 0;
}
