#include "studies/common/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace concord {

namespace {

std::string Clock(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60)
                   : fmt::format("{:02}:{:02}", t / 60, t % 60);
}

}  // namespace

Progress::Progress(std::string what, std::size_t total, std::size_t done, std::FILE* stream)
    : what_(std::move(what)), total_(total), done_(done), start_done_(done), stream_(stream),
      tty_(isatty(fileno(stream)) != 0), start_(std::chrono::steady_clock::now()), last_draw_(start_),
      last_line_done_(done) {
  if (!tty_ && done > 0) std::fprintf(stream_, "%s: resuming, %zu of %zu already done\n", what_.c_str(), done, total);
}

void Progress::Tick(PointStatus status) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (status == PointStatus::kDiverged) ++diverged_;
  if (status == PointStatus::kFailed) ++failed_;
  Draw(false);
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  Draw(true);
}

void Progress::Draw(bool final) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  const std::size_t ran = done_ - start_done_;
  const double rate = elapsed > 0 ? static_cast<double>(ran) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : NAN;
  const std::string counts = diverged_ + failed_ ? fmt::format(", {} diverged, {} failed", diverged_, failed_) : "";
  if (tty_) {
    if (!final && since < 0.1 && done_ != total_) return;
    constexpr int kWidth = 30;
    const int filled = total_ ? static_cast<int>(kWidth * done_ / total_) : kWidth;
    std::fprintf(stream_, "\r%s [%s%s] %zu/%zu  %.3g points/s  ETA %s%s\033[K%s", what_.c_str(),
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), done_, total_, rate,
                 Clock(eta).c_str(), counts.c_str(), final ? "\n" : "");
  } else {
    const std::size_t step = std::max<std::size_t>(1, total_ / 20);
    if (!final && done_ - last_line_done_ < step && since < 10.0) return;
    if (final && done_ == last_line_done_ && done_ != start_done_) return;
    std::fprintf(stream_, "%s: %zu/%zu points (%.0f %%), %.3g points/s, ETA %s%s\n", what_.c_str(), done_, total_,
                 total_ ? 100.0 * static_cast<double>(done_) / static_cast<double>(total_) : 100.0, rate,
                 final ? "0 s" : Clock(eta).c_str(), counts.c_str());
    last_line_done_ = done_;
  }
  std::fflush(stream_);
  last_draw_ = now;
}

RunProgress::RunProgress(std::string what, double horizon, std::FILE* stream)
    : what_(std::move(what)), horizon_(horizon), stream_(stream) {
  const bool tty = isatty(fileno(stream)) != 0;
  every_ = tty ? 5.0 : 10.0;
  first_ = tty ? 5.0 : 60.0;
  start_ = std::chrono::steady_clock::now();
}

void RunProgress::Sample(double t, const double*, const double*, const double*) {
  t_ = t;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (elapsed < first_ || (last_ >= 0.0 && elapsed - last_ < every_)) return;
  Line(t, elapsed);
}

void RunProgress::Finish() {
  if (last_ < 0.0) return;
  Line(t_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
}

void RunProgress::Line(double t, double elapsed) {
  const double done = horizon_ > 0 ? std::clamp(t / horizon_, 0.0, 1.0) : 1.0;
  const double left = done > 0 ? elapsed * (1.0 - done) / done : NAN;
  std::fprintf(stream_, "%s: t = %.4g s of %.4g s (%.0f %%), %s elapsed, about %s left\n", what_.c_str(), t,
               horizon_, 100.0 * done, Clock(elapsed).c_str(), Clock(left).c_str());
  std::fflush(stream_);
  last_ = elapsed;
}

}  // namespace concord
