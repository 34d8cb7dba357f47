// The scenario loader on arbitrary text (tests/fuzz/targets.h: RunScenario).
#include "tests/fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = concord::fuzz::WriteInput(data, size);
  concord::fuzz::ExpectOnlyInputErrors("scenario", [&] { concord::fuzz::RunScenario(path); });
  return 0;
}
