// The sweep-spec loader on arbitrary text (tests/fuzz/targets.h: RunSweepSpec).
#include "tests/fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = concord::fuzz::WriteInput(data, size);
  concord::fuzz::ExpectOnlyInputErrors("sweep_spec", [&] { concord::fuzz::RunSweepSpec(path); });
  return 0;
}
