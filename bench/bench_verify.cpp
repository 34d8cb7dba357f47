// concord verify on the paper scenario, report included: wall time (median of runs). Goal: < 5 s
// on one core. Prints the figure; asserts nothing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include "studies/commands/commands.h"

int main() {
  namespace fs = std::filesystem;
  concord::VerifyOptions o;
  o.scenario = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";
  o.out = (fs::temp_directory_path() / "concord_bench_verify").string();
  o.force = true;
  std::vector<double> walls;
  for (int k = 0; k < 5; ++k) {
    std::ostringstream sink;  // the command's table is not the point here
    auto* old = std::cout.rdbuf(sink.rdbuf());
    const auto t0 = std::chrono::steady_clock::now();
    concord::RunVerify(o);
    walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::cout.rdbuf(old);
  }
  std::sort(walls.begin(), walls.end());
  std::printf("concord verify, paper scenario (100 s, noise on), report.json + report.html: median %.3f s "
              "(min %.3f, max %.3f) over %zu runs; goal < 5 s: %s\n",
              walls[walls.size() / 2], walls.front(), walls.back(), walls.size(),
              walls[walls.size() / 2] < 5.0 ? "met" : "NOT met");
  return 0;
}
