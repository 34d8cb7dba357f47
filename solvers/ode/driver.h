// One event driver for every integrator backend. It owns what is common to all of them — the
// system's breakpoints (stop time + reinitialisation, as SUNDIALS' cvDisc_dns example does),
// time events from any number of sources merged into one queue, state events (root location on
// the backend's steps, or the backend's own), the output grid, the step budget of the whole run,
// a cancellation flag, a dense-output history — and leaves the steps to a backend
// (solvers/ode/backend.h). What happens at an event is an EventHandler's decision, as in Drake's
// Simulator: stop, or change the state or the system and go on.
//
// A run is a sequence of pieces: a piece ends at the next time event, at a state event, or at t1,
// and the handler is called there once. Inside a piece the system is fixed; its breakpoints cut
// it into segments. After a handled event the backend starts afresh (Restart::kFresh) and the
// quadratures of the new piece are added to those before it.
#pragma once

#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "solvers/ode/backend.h"
#include "solvers/ode/history.h"
#include "solvers/ode/integrator.h"

namespace concord::ode {

// A source of time events (faults' discontinuities, planned edits, sample instants, switching
// graphs): the run stops exactly at each time it gives and the handler decides what happens.
class TimeEventSource {
 public:
  virtual ~TimeEventSource() = default;
  // The first event time strictly after t (+infinity: none). Asked again after every event, so
  // the answer may depend on what the handler did.
  virtual double NextTime(double t) const = 0;
};

// A fixed list of times.
class TimeList final : public TimeEventSource {
 public:
  explicit TimeList(std::vector<double> times);
  double NextTime(double t) const override;

 private:
  std::vector<double> times_;  // sorted
};

// origin + k * period, for every integer k.
class PeriodicTimes final : public TimeEventSource {
 public:
  PeriodicTimes(double origin, double period);
  double NextTime(double t) const override;

 private:
  double origin_, period_;
};

// A source defined by a function (for state the caller keeps itself).
class FunctionTimeEvents final : public TimeEventSource {
 public:
  explicit FunctionTimeEvents(std::function<double(double)> next) : next_(std::move(next)) {}
  double NextTime(double t) const override { return next_(t); }

 private:
  std::function<double(double)> next_;
};

struct Event {
  enum class Kind {
    kTime,   // one or more time-event sources are due at t
    kState,  // a root function crossed zero at t
    kEnd,    // the run reached t1 (the handler's action is then ignored)
  };
  Kind kind = Kind::kEnd;
  double t = 0.0;
  std::vector<int> sources;  // kTime: the sources due at t, by the order they were added
  std::vector<int> roots;    // kState: per root function +1 rose, -1 fell, 0 none
};

// What a handler sees at an event and may change.
struct EventContext {
  double t = 0.0;
  std::vector<double>& y;          // the state at t; the handler may change it
  const std::vector<double>& q;    // the quadratures at t, over the whole run so far
  const IntegratorStats& stats;    // the run's counters so far
  OdeSystem& system;               // the system of the piece that ended
  OdeSystem* next_system = nullptr;  // set: the next piece runs this system instead
};

enum class EventAction { kContinue, kStop };

class EventHandler {
 public:
  virtual ~EventHandler() = default;
  virtual EventAction OnEvent(const Event& event, EventContext& context) = 0;
};

// Called once per output grid point, in order, with the state and the quadratures there (for
// streaming writers, plots, recorders).
class OutputSink {
 public:
  virtual ~OutputSink() = default;
  virtual void Sample(double t, const double* y, const double* q) = 0;
};

class FunctionSink final : public OutputSink {
 public:
  explicit FunctionSink(OutputFn fn) : fn_(std::move(fn)) {}
  void Sample(double t, const double* y, const double* q) override { fn_(t, y, q); }

 private:
  OutputFn fn_;
};

class Driver {
 public:
  // Checks the options and makes the backend options.name is registered under (throws as
  // MakeIntegrator does).
  explicit Driver(IntegratorOptions options);
  ~Driver();
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  const IntegratorOptions& options() const { return options_; }
  const IntegratorEntry& entry() const { return *entry_; }

  // Time events: the sources are kept by reference and must outlive Run.
  void AddTimeEvents(const TimeEventSource& source) { sources_.push_back(&source); }
  // Without a handler the run stops, kOk, at the first event (as Integrate does).
  void SetEventHandler(EventHandler* handler) { handler_ = handler; }
  // Raised (from any thread): the run stops before its next step with kCancelled. A process-wide
  // stop request (solvers/common/interrupt.h, raised by SIGINT/SIGTERM) is checked at the same
  // place and throws Interrupted instead: the command unwinds rather than reporting a result.
  void SetCancelFlag(const std::atomic<bool>* flag) { cancel_ = flag; }
  // At most this many handled events in a run (then kTooMuchWork).
  void SetMaxEvents(long max_events) { max_events_ = max_events; }
  // Keep y over [t - window, t] while running (history()); costs one f evaluation per step.
  void KeepHistory(double window) { history_.SetWindow(window); }
  const DenseHistory& history() const { return history_; }

  // Integrates from (t0, y0) to t1. Never throws on numerical failure (the status says what
  // happened and where); throws InputError (DimensionError for y0) for a malformed problem or a
  // system the backend cannot take.
  IntegrationResult Run(OdeSystem& system, double t0, double t1, const std::vector<double>& y0,
                        OutputSink& sink);

 private:
  friend class RunLoop;
  IntegratorOptions options_;
  const IntegratorEntry* entry_;
  std::unique_ptr<Backend> backend_;
  std::vector<const TimeEventSource*> sources_;
  EventHandler* handler_ = nullptr;
  const std::atomic<bool>* cancel_ = nullptr;
  long max_events_ = 1'000'000;
  DenseHistory history_;
};

}  // namespace concord::ode
