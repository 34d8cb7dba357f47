// Progress of a sweep on stderr: a bar with rate and ETA on a terminal, plain lines (about every
// 5 % or 10 s) otherwise. The only thing a sweep prints while it runs.
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

#include "lib/network/simulation.h"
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

// Progress of one long run on stderr, from its output samples: on a terminal a line every 5 s of
// wall time once the run has lasted 5 s; otherwise (a log) every 10 s once it has lasted 60 s, so
// that the runs of the test suite and of compare_outputs print nothing. Never in an output file.
class RunProgress final : public SampleSink {
 public:
  RunProgress(std::string what, double horizon, std::FILE* stream = stderr);
  void Sample(double t, const double* y, const double* u, const double* q) override;
  void Finish();  // a closing line, when any was printed

 private:
  void Line(double t, double elapsed);
  std::string what_;
  double horizon_;
  std::FILE* stream_;
  double every_, first_;
  std::chrono::steady_clock::time_point start_;
  double last_ = -1.0;  // elapsed at the last line (< 0: none yet)
  double t_ = 0.0;
};

}  // namespace concord
