#include "solvers/common/interrupt.h"

#include <atomic>

namespace concord {

namespace {

// A signal handler may touch only lock-free atomics (or volatile sig_atomic_t).
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

}  // namespace

void RequestInterrupt(int signal) noexcept {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal, std::memory_order_relaxed);
}

int InterruptSignal() noexcept { return g_signal.load(std::memory_order_relaxed); }

void ThrowIfInterrupted() {
  if (const int s = InterruptSignal()) throw Interrupted(s);
}

void ClearInterrupt() noexcept { g_signal.store(0, std::memory_order_relaxed); }

}  // namespace concord
