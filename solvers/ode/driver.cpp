#include "solvers/ode/driver.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "solvers/common/errors.h"
#include "solvers/common/interrupt.h"
#include "solvers/ode/backend_support.h"
#include "solvers/ode/monotone_quadratures.h"
#include "solvers/ode/output_grid.h"
#include "solvers/ode/root_tracker.h"

namespace concord::ode {

TimeList::TimeList(std::vector<double> times) : times_(std::move(times)) {
  std::sort(times_.begin(), times_.end());
}

double TimeList::NextTime(double t) const {
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  return it == times_.end() ? std::numeric_limits<double>::infinity() : *it;
}

PeriodicTimes::PeriodicTimes(double origin, double period) : origin_(origin), period_(period) {
  if (!std::isfinite(origin) || !(period > 0.0) || !std::isfinite(period)) {
    throw InputError("ode::PeriodicTimes", "", "expected a finite origin and a period > 0, got " +
                                                   FormatTime(origin) + " and " + FormatTime(period));
  }
}

double PeriodicTimes::NextTime(double t) const {
  // The estimate can be off by one through rounding; settle it with the formula itself.
  double k = std::floor((t - origin_) / period_) + 1.0;
  while (origin_ + (k - 1.0) * period_ > t) k -= 1.0;
  while (!(origin_ + k * period_ > t)) k += 1.0;
  return origin_ + k * period_;
}

Driver::Driver(IntegratorOptions options) : options_(std::move(options)) {
  CheckIntegratorOptions(options_);
  entry_ = &Integrators().Get(options_.name, "", "integrator.name");
}

Driver::~Driver() = default;

// One run of a Driver: the pieces, their segments and steps. Lives for one Driver::Run.
class RunLoop {
 public:
  RunLoop(Driver& driver, OdeSystem& system, double t0, double t1, OutputSink& sink);
  IntegrationResult Run(const std::vector<double>& y0);

 private:
  enum class PieceEnd { kReached, kState, kFailed };

  void BindSystem(OdeSystem& system);
  double NextTimeEvent(double t, std::vector<int>& due) const;
  PieceEnd RunPiece(double ta, double tb, bool first, bool ends_run);
  PieceEnd RunSegment(double ta, double tb);
  PieceEnd LocatedEvent(double t_start, double t_step_end);
  PieceEnd NativeEvent(const StepResult& r);
  bool HandleEvent(const Event& event);  // false: the run ends here
  void EndRun(double t);
  bool EmitUpTo(double limit);
  void Emit(double t, const double* y, const double* q);
  bool AddHistory(double t, const double* y);
  bool QuadraturesHold(double t_start, double t_end, const double* q);
  void TakeBackendState();
  const std::vector<double>& QuadraturesSoFar();
  IntegratorStats Stats() const;
  PieceEnd Fail(IntegratorStatus status, std::string message);
  PieceEnd FailNonFinite(double t_fail) {
    return Fail(IntegratorStatus::kNonFinite,
                NonFiniteMessage(options_.name, t_fail, result_.t_reached));
  }
  IntegrationResult Finish();

  Driver& driver_;
  const IntegratorOptions& options_;
  Backend& backend_;
  const bool native_roots_;
  const bool accumulate_;  // with a handler, quadratures add up over pieces
  OdeSystem* system_;
  const double t0_, t1_;
  OutputSink& sink_;
  const int n_, nq_;
  const Stopwatch clock_;

  std::optional<detail::RootTracker> roots_;
  std::optional<detail::OutputGrid> grid_;
  std::optional<detail::MonotoneQuadratures> monotone_;  // the system's quadratures cannot decrease
  double seg_tol_ = 0.0;
  std::vector<double> y_, q_piece_, q_base_, q_total_, q_out_;  // q_* sized max(nq, 1)
  // The backend's own quadratures at the piece's last segment end: it restarts from them, never
  // from the values the guard reports (q_piece_), so a held value changes no step it takes.
  std::vector<double> q_backend_;
  std::vector<double> ye_, qe_, yo_, qo_, f_;
  Event pending_;  // the event that ended the last piece
  long steps_before_piece_ = 0, piece_steps_ = 0;
  long restarts_ = 0, events_ = 0, history_evals_ = 0;
  IntegrationResult result_;
};

RunLoop::RunLoop(Driver& driver, OdeSystem& system, double t0, double t1, OutputSink& sink)
    : driver_(driver),
      options_(driver.options_),
      backend_(*driver.backend_),
      native_roots_(driver.entry_->capabilities.native_state_events),
      accumulate_(driver.handler_ != nullptr),
      system_(&system),
      t0_(t0),
      t1_(t1),
      sink_(sink),
      n_(system.StateSize()),
      nq_(system.QuadratureSize()) {
  const std::size_t nqs = static_cast<std::size_t>(std::max(nq_, 1));
  q_piece_.assign(nqs, 0.0);
  q_base_ = q_total_ = q_out_ = qe_ = qo_ = q_backend_ = q_piece_;
  ye_.assign(n_, 0.0);
  yo_ = f_ = ye_;
  result_.options = options_;
  result_.t_reached = t0;
}

void RunLoop::BindSystem(OdeSystem& system) {
  system_ = &system;
  backend_.Bind(system);
  if (!native_roots_) roots_.emplace(system);
  monotone_.reset();
  if (nq_ > 0 && system.QuadraturesNonDecreasing()) {
    // A step's error may reach its tolerance in every component at once under CVODES' RMS norm.
    const double scale = std::sqrt(static_cast<double>(n_ + nq_));
    monotone_.emplace(nq_, options_.rtol, options_.atol, scale);
  }
}

IntegrationResult RunLoop::Run(const std::vector<double>& y0) {
  BindSystem(*system_);
  driver_.history_.Clear();
  y_ = y0;
  double t = t0_;
  for (bool first = true;; first = false) {
    std::vector<int> due;
    const double next = NextTimeEvent(t, due);
    const bool ends_run = !(next < t1_);
    const PieceEnd end = RunPiece(t, ends_run ? t1_ : next, first, ends_run);
    if (end == PieceEnd::kFailed) return Finish();
    if (end == PieceEnd::kReached) {
      pending_ = Event{ends_run ? Event::Kind::kEnd : Event::Kind::kTime, ends_run ? t1_ : next,
                       ends_run ? std::vector<int>{} : due, {}};
    }
    t = pending_.t;
    if (!HandleEvent(pending_)) return Finish();
  }
}

double RunLoop::NextTimeEvent(double t, std::vector<int>& due) const {
  double next = std::numeric_limits<double>::infinity();
  std::vector<double> times;
  for (const TimeEventSource* source : driver_.sources_) {
    const double s = source->NextTime(t);
    CONCORD_THROW_UNLESS(s > t || std::isnan(s), "a time-event source gave " + FormatTime(s) +
                                                     ", not after t = " + FormatTime(t));
    times.push_back(s);
    if (s < next) next = s;
  }
  for (std::size_t k = 0; k < times.size(); ++k)
    if (times[k] == next) due.push_back(static_cast<int>(k));
  return next;
}

// One piece [ta, tb] on a fixed system: its segments between breakpoints, each started by a
// reinitialisation (fresh for the first), the grid points of the piece emitted on the way.
RunLoop::PieceEnd RunLoop::RunPiece(double ta, double tb, bool first, bool ends_run) {
  const std::vector<double> ends = detail::SegmentEnds(*system_, ta, tb);
  seg_tol_ = detail::TimeTolerance(ta, tb);
  const double origin = std::isnan(options_.output_origin) ? t0_ : options_.output_origin;
  grid_.emplace(origin, ta, tb, options_.output_dt, first && options_.output_at_t0,
                ends_run && options_.output_at_t1);
  steps_before_piece_ = backend_.Stats().steps;
  piece_steps_ = 0;
  if (!first) ++restarts_;
  system_->BeginSegment(ta, ends.size() > 1 ? ends[1] : tb);
  std::fill(q_piece_.begin(), q_piece_.end(), 0.0);
  std::fill(q_backend_.begin(), q_backend_.end(), 0.0);
  if (monotone_) monotone_->Reset();
  while (!grid_->Done() && grid_->Next() <= ta + seg_tol_) {
    Emit(grid_->Next(), y_.data(), q_piece_.data());
    grid_->Advance();
  }
  for (std::size_t s = 0; s + 1 < ends.size(); ++s) {
    const double sa = ends[s], sb = ends[s + 1];
    if (s > 0) {
      system_->BeginSegment(sa, sb);
      ++restarts_;
    }
    const auto how = s == 0 ? Backend::Restart::kFresh : Backend::Restart::kBreakpoint;
    const StepResult r = backend_.Reinitialise(sa, y_.data(), q_backend_.data(), how);
    if (r.failed()) {
      result_.t_reached = r.t_good;
      return Fail(r.status, r.message);
    }
    if (roots_ && !roots_->Reset(sa, y_.data())) return FailNonFinite(sa);
    if (!AddHistory(sa, y_.data())) return FailNonFinite(sa);
    const PieceEnd end = RunSegment(sa, sb);
    if (end != PieceEnd::kReached) return end;
    TakeBackendState();
    if (s + 2 < ends.size()) system_->AtBreakpoint(sb, y_.data());
  }
  return PieceEnd::kReached;
}

// Steps from ta to the segment end tb, or to a state event inside.
RunLoop::PieceEnd RunLoop::RunSegment(double ta, double tb) {
  const std::atomic<bool>* cancel = driver_.cancel_;
  while (true) {
    if (steps_before_piece_ + piece_steps_ >= options_.max_steps) {
      return Fail(IntegratorStatus::kTooMuchWork,
                  TooMuchWorkMessage(options_.name, options_.max_steps, t1_, result_.t_reached));
    }
    ThrowIfInterrupted();  // a signal's stop request unwinds the whole command (Interrupted)
    if (cancel && cancel->load(std::memory_order_relaxed)) {
      return Fail(IntegratorStatus::kCancelled,
                  options_.name + ": cancelled at t = " + FormatTime(result_.t_reached));
    }
    const double t_start = result_.t_reached;
    const StepResult r = backend_.Step(tb, seg_tol_);
    if (r.failed()) {
      result_.t_reached = r.t_good;
      return Fail(r.status, r.message);
    }
    if (r.outcome == StepResult::Outcome::kRoot) return NativeEvent(r);
    ++piece_steps_;
    if (roots_) {
      const auto check = roots_->Step(r.t, backend_.State());
      if (check == detail::RootTracker::Check::kNonFinite) return FailNonFinite(r.t);
      if (check == detail::RootTracker::Check::kCrossed) return LocatedEvent(t_start, r.t);
    }
    if (!QuadraturesHold(t_start, r.t, backend_.Quadratures())) return PieceEnd::kFailed;
    result_.t_reached = r.t;
    system_->OnStep(r.t, backend_.State());
    if (!AddHistory(r.t, backend_.State())) return FailNonFinite(r.t);
    if (!EmitUpTo(r.reached ? tb + seg_tol_ : r.t)) return FailNonFinite(r.t);
    if (r.reached) return PieceEnd::kReached;
  }
}

// A crossing in the last step [t_start, t_step_end]: located on the backend's state inside it,
// the step cut short there, and the grid points up to the event given.
RunLoop::PieceEnd RunLoop::LocatedEvent(double t_start, double t_step_end) {
  bool state_ok = true;
  auto state_at = [&](double s, double* y) {
    if (!backend_.EventState(s, y, qe_.data())) state_ok = false;
  };
  StateEvent ev;
  if (!roots_->Locate(t_start, t_step_end, state_at, ye_.data(), ev.t, ev.roots) || !state_ok ||
      !AllFinite(ye_.data(), n_) || !AllFinite(qe_.data(), nq_)) {
    return FailNonFinite(t_step_end);
  }
  if (!QuadraturesHold(t_start, ev.t, qe_.data())) return PieceEnd::kFailed;
  backend_.EndStepAt(ev.t, ye_.data(), qe_.data());
  result_.t_reached = ev.t;
  system_->OnStep(ev.t, ye_.data());
  if (!AddHistory(ev.t, ye_.data())) return FailNonFinite(ev.t);
  const double bound = ev.t + detail::OutputGrid::BoundaryTolerance(options_.output_dt, ev.t);
  if (!EmitUpTo(bound)) return FailNonFinite(ev.t);
  TakeBackendState();
  pending_ = Event{Event::Kind::kState, ev.t, {}, std::move(ev.roots)};
  return PieceEnd::kState;
}

// A root the backend found itself; its state is at the root.
RunLoop::PieceEnd RunLoop::NativeEvent(const StepResult& r) {
  if (!QuadraturesHold(result_.t_reached, r.t, backend_.Quadratures())) return PieceEnd::kFailed;
  result_.t_reached = r.t;
  system_->OnStep(r.t, backend_.State());
  if (!AddHistory(r.t, backend_.State())) return FailNonFinite(r.t);
  const double bound = r.t + detail::OutputGrid::BoundaryTolerance(options_.output_dt, r.t);
  if (!EmitUpTo(bound)) return FailNonFinite(r.t);
  TakeBackendState();
  pending_ = Event{Event::Kind::kState, r.t, {}, r.roots};
  return PieceEnd::kState;
}

// The end of a piece: the handler decides (without one, the run stops at any event).
bool RunLoop::HandleEvent(const Event& event) {
  if (accumulate_)
    for (int k = 0; k < nq_; ++k) q_base_[k] += q_piece_[k];
  const bool stop_here = event.kind == Event::Kind::kEnd;
  EventAction action = EventAction::kStop;
  OdeSystem* next = nullptr;
  if (driver_.handler_) {
    const IntegratorStats stats = Stats();
    EventContext context{event.t, y_, QuadraturesSoFar(), stats, *system_};
    action = driver_.handler_->OnEvent(event, context);
    next = context.next_system;
  }
  if (stop_here || action == EventAction::kStop) {
    if (event.kind == Event::Kind::kState) result_.event = StateEvent{event.t, event.roots};
    if (event.kind == Event::Kind::kTime) result_.time_event = TimeEventStop{event.t, event.sources};
    EndRun(event.t);
    return false;
  }
  if (next && next != system_) {
    if (next->StateSize() != n_ || next->QuadratureSize() != nq_ || next->RootCount() < 0) {
      throw InputError(kRunSource, "EventContext.next_system",
                       "has " + std::to_string(next->StateSize()) + " states and " +
                           std::to_string(next->QuadratureSize()) + " quadratures, expected " +
                           std::to_string(n_) + " and " + std::to_string(nq_) +
                           " (and a root count >= 0)");
    }
    BindSystem(*next);
  }
  // Times within the tolerance of t1 are t1: no piece starts there.
  if (event.t >= t1_ - detail::TimeTolerance(t0_, t1_)) {
    EndRun(t1_);
    return false;
  }
  if (++events_ >= driver_.max_events_) {
    Fail(IntegratorStatus::kTooMuchWork,
         options_.name + ": more than " + std::to_string(driver_.max_events_) +
             " events before t = " + FormatTime(t1_) + " (stopped at t = " + FormatTime(event.t) + ")");
    return false;
  }
  return true;
}

void RunLoop::EndRun(double t) {
  result_.t_reached = t;
  result_.y_end = y_;
  const std::vector<double>& q = QuadraturesSoFar();
  result_.q_end.assign(q.begin(), q.begin() + nq_);
}

const std::vector<double>& RunLoop::QuadraturesSoFar() {
  // After HandleEvent folded the piece in, q_base_ holds the run's quadratures.
  return accumulate_ ? q_base_ : q_piece_;
}

void RunLoop::TakeBackendState() {
  const double* y = backend_.State();
  const double* q = backend_.Quadratures();
  std::copy(y, y + n_, y_.begin());
  std::copy(q, q + nq_, q_backend_.begin());
  if (monotone_) q = monotone_->held();
  std::copy(q, q + nq_, q_piece_.begin());
}

bool RunLoop::EmitUpTo(double limit) {
  bool ok = true;
  while (!grid_->Done() && grid_->Next() <= limit) {
    const double t = grid_->Next();
    if (!backend_.DenseOutput(t, yo_.data(), qo_.data())) ok = false;
    if (monotone_) monotone_->FloorSample(qo_.data());
    Emit(t, yo_.data(), qo_.data());
    grid_->Advance();
  }
  return ok;
}

void RunLoop::Emit(double t, const double* y, const double* q) {
  if (!accumulate_) {
    sink_.Sample(t, y, q);
    return;
  }
  for (int k = 0; k < nq_; ++k) q_out_[k] = q_base_[k] + q[k];
  sink_.Sample(t, y, q_out_.data());
}

// The step [t_start, t_end] ended with quadratures q: held non-decreasing, or the run fails when
// one fell beyond the step's tolerance (its integral is then not resolved by these steps).
bool RunLoop::QuadraturesHold(double t_start, double t_end, const double* q) {
  if (!monotone_ || monotone_->AtStepEnd(q)) return true;
  const detail::MonotoneQuadratures::Fall& f = monotone_->fallen();
  const bool unchecked = driver_.entry_->capabilities.quadrature_error_control && !options_.quadrature_error_control;
  result_.t_reached = t_start;
  Fail(IntegratorStatus::kFailed,
       options_.name + ": " + system_->QuadratureName(f.k) + " fell from " + FormatTime(f.from) + " to " +
           FormatTime(f.to) + " in the step from t = " + FormatTime(t_start) + " to " + FormatTime(t_end) +
           ", more than the step's tolerance (" + FormatTime(f.slack) + "), although its integrand is >= 0: " +
           (unchecked ? "the quadratures are integrated without error control (set quadrature_error_control)"
                      : "the steps do not resolve it (lower rtol or max_step)"));
  return false;
}

bool RunLoop::AddHistory(double t, const double* y) {
  DenseHistory& history = driver_.history_;
  if (!history.enabled()) return true;
  ++history_evals_;
  if (!system_->Rhs(t, y, f_.data()) || !AllFinite(f_.data(), n_)) return false;
  history.Add(t, y, f_.data(), n_);
  return true;
}

IntegratorStats RunLoop::Stats() const {
  IntegratorStats s = backend_.Stats();
  s.restarts = restarts_;
  s.rhs_evals += history_evals_;
  s.wall_time_s = clock_.Seconds();
  return s;
}

RunLoop::PieceEnd RunLoop::Fail(IntegratorStatus status, std::string message) {
  result_.status = status;
  result_.message = std::move(message);
  if (status == IntegratorStatus::kCancelled) {
    // Cancelled between steps: the state at t_reached is good, so give it.
    TakeBackendState();
    if (accumulate_)
      for (int k = 0; k < nq_; ++k) q_base_[k] += q_piece_[k];
    result_.y_end = y_;
    const std::vector<double>& q = QuadraturesSoFar();
    result_.q_end.assign(q.begin(), q.begin() + nq_);
  }
  return PieceEnd::kFailed;
}

IntegrationResult RunLoop::Finish() {
  // "ok" claims the run reached t1, or stopped at an event it reports: anything else is a failure
  // that says where it stopped, never an ok short of the horizon.
  const bool at_event = result_.event.has_value() || result_.time_event.has_value();
  if (result_.ok() && !at_event && !(result_.t_reached >= t1_ - detail::TimeTolerance(t0_, t1_))) {
    result_.status = IntegratorStatus::kFailed;
    result_.message = options_.name + ": stopped at t = " + FormatTime(result_.t_reached) + " without an event, before t1 = " +
                      FormatTime(t1_);
  }
  result_.stats = Stats();
  return std::move(result_);
}

IntegrationResult Driver::Run(OdeSystem& system, double t0, double t1,
                              const std::vector<double>& y0, OutputSink& sink) {
  detail::CheckProblem(system, t0, t1, y0);
  backend_ = entry_->factory(options_);
  RunLoop loop(*this, system, t0, t1, sink);
  return loop.Run(y0);
}

}  // namespace concord::ode
