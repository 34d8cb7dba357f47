// A process-wide request to stop, raised by a signal handler (SIGINT, SIGTERM) and checked where
// work can stop cleanly: between the event driver's steps and at the top of long loops (sweep
// points, synthesis robots, verify samples). A check throws Interrupted, so the stack unwinds and
// every destructor (the temporary output folder's included) runs; the CLI maps it to 128 + signal.
#pragma once

namespace concord {

// Deliberately not a std::exception: the sites that turn a std::exception into a failed result
// (a sweep point's failure, a solver's callback) must let an interruption through.
class Interrupted {
 public:
  explicit Interrupted(int signal) : signal_(signal) {}
  int signal() const { return signal_; }
  int exit_code() const { return 128 + signal_; }  // the shell's convention: 130 SIGINT, 143 SIGTERM

 private:
  int signal_;
};

// Async-signal-safe (one lock-free atomic store): the first signal is kept.
void RequestInterrupt(int signal) noexcept;
// The signal that asked to stop, 0 when none did (any thread).
int InterruptSignal() noexcept;
inline bool InterruptRequested() noexcept { return InterruptSignal() != 0; }
// Throws Interrupted when a stop was requested.
void ThrowIfInterrupted();
// Forgets a request (tests, and a library caller that handled it).
void ClearInterrupt() noexcept;

}  // namespace concord
