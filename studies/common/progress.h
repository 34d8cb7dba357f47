// Progress of a sweep on stderr: a bar with rate and ETA on a terminal, plain lines (about every
// 5 % or 10 s) otherwise. The only thing a sweep prints while it runs.
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

#include "studies/sweep/status.h"

namespace concord {

class Progress {
 public:
  // total: every unit of work; done: already done before this run (a resumed sweep).
  Progress(std::string what, std::size_t total, std::size_t done, std::FILE* stream = stderr);
  // One point finished; diverged and failed points are counted and shown.
  void Tick(PointStatus status = PointStatus::kOk);
  void Finish();

 private:
  void Draw(bool final);
  std::mutex mutex_;
  std::string what_;
  std::size_t total_, done_, start_done_;
  std::size_t diverged_ = 0, failed_ = 0;
  std::FILE* stream_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::size_t last_line_done_ = 0;
};

}  // namespace concord
