// The gains loader on arbitrary text: LoadGains, then CompleteGains under both law.gains_from
// readings (tests/fuzz/targets.h), each stage on its own so that a refusal in one does not hide
// the other.
#include "tests/fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)concord::fuzz::PaperRobots();  // outside the timed input, and never a finding of it
  const std::string path = concord::fuzz::WriteInput(data, size);
  concord::GainSet loaded;
  bool ok = false;
  concord::fuzz::ExpectOnlyInputErrors("gains", [&] {
    loaded = concord::LoadGains(path);
    ok = true;
  });
  if (!ok) return 0;
  for (const char* from : {"P", "file"})
    concord::fuzz::ExpectOnlyInputErrors("gains", [&] { concord::fuzz::CompleteAndWrite(loaded, from); });
  return 0;
}
