// synth.json as the CLI tests compare it.
#pragma once

#include <nlohmann/json.hpp>

#include "tests/common/concord_cli.h"

namespace concord_test {

// synth.json in OUT without its wall-clock timings (the rest is deterministic).
inline nlohmann::json SynthJsonUntimed(const fs::path& out) {
  nlohmann::json j = nlohmann::json::parse(Slurp(out / "synth.json"));
  for (auto& r : j["robots"]) r.erase("wall_time_s");
  return j;
}

}  // namespace concord_test
