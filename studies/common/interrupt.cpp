#include "studies/common/interrupt.h"

#include <signal.h>

#include <initializer_list>

#include "solvers/common/interrupt.h"

namespace concord {

namespace {

extern "C" void OnStopSignal(int signal) { RequestInterrupt(signal); }

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: a write interrupted by the signal carries on; SA_RESETHAND: the second signal kills.
  action.sa_flags = SA_RESTART | SA_RESETHAND;
  for (int s : {SIGINT, SIGTERM}) sigaction(s, &action, nullptr);
}

}  // namespace concord
