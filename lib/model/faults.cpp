#include "lib/model/faults.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "solvers/common/errors.h"

namespace concord {

namespace {

std::string Str(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Two times closer than this are one event (grid times k*T carry rounding of order eps*|t|).
double Tolerance(double t) { return 1e-12 * std::max(1.0, std::abs(t)); }

bool HasNoise(const FaultSignal& sig) {
  return std::any_of(sig.terms.begin(), sig.terms.end(),
                     [](const FaultTerm& term) { return term.kind == FaultTerm::Kind::kNoise; });
}

// Sample times are the doubles k*T (computed, never accumulated). The sample holding t is the
// largest k with k*T <= t; floor(t / T) can be off by one next to a grid point, so correct it
// against the same products the discontinuity list uses.
std::int64_t SampleIndex(double t, double T) {
  auto k = static_cast<std::int64_t>(std::floor(t / T));
  while (static_cast<double>(k + 1) * T <= t) ++k;
  while (static_cast<double>(k) * T > t) --k;
  return k;
}

struct Event {
  double t;
  bool window_end;  // a t_on or t_off: kept in preference to a grid time within tolerance
};

// Sorts and merges events closer than Tolerance, keeping a window end's exact value if any.
std::vector<double> SortedUnique(std::vector<Event> events) {
  std::sort(events.begin(), events.end(), [](const Event& x, const Event& y) { return x.t < y.t; });
  std::vector<Event> kept;
  kept.reserve(events.size());
  for (const Event& e : events) {
    if (!kept.empty() && e.t - kept.back().t <= Tolerance(e.t)) {
      if (e.window_end && !kept.back().window_end) kept.back() = e;
      continue;
    }
    kept.push_back(e);
  }
  std::vector<double> out;
  out.reserve(kept.size());
  for (const Event& e : kept) out.push_back(e.t);
  return out;
}

void CheckRange(double t0, double t1, const char* who) {
  if (std::isnan(t0) || std::isnan(t1))
    throw InputError(std::string("FaultModel::") + who, "[t0, t1]", "the time range is NaN");
}

// A signal or a term the caller built wrong: "FaultModel: signals[2].terms[0].sigma: ...".
[[noreturn]] void Refuse(const std::string& field, const std::string& what) {
  throw InputError("FaultModel", field, what);
}

void CheckTerm(const FaultTerm& term, const std::string& at) {
  auto finite = [&](double v, const char* name) {
    if (!std::isfinite(v)) Refuse(at + name, "must be finite, got " + Str(v));
  };
  switch (term.kind) {
    case FaultTerm::Kind::kConstant:
      finite(term.b, "b");
      return;
    case FaultTerm::Kind::kRamp:
      finite(term.a, "a");
      finite(term.b, "b");
      return;
    case FaultTerm::Kind::kNoise:
      finite(term.mean, "mean");
      finite(term.sigma, "sigma");
      if (term.sigma < 0.0) Refuse(at + "sigma", "must be >= 0, got " + Str(term.sigma));
      return;
  }
  Refuse(at + "kind", "unknown term kind");
}

void CheckSignal(const FaultSignal& sig, std::size_t s) {
  const std::string at = "signals[" + std::to_string(s) + "].";
  if (sig.robot < 1)
    Refuse(at + "robot", "must be >= 1 (the leader 0 is fault-free), got " + std::to_string(sig.robot));
  if (sig.component < 0) Refuse(at + "component", "must be >= 0, got " + std::to_string(sig.component));
  if (!std::isfinite(sig.t_on)) Refuse(at + "t_on", "must be finite, got " + Str(sig.t_on));
  if (std::isnan(sig.t_off)) Refuse(at + "t_off", "is NaN");
  if (!(sig.t_on <= sig.t_off))
    Refuse(at + "t_on", "must be <= t_off, got [" + Str(sig.t_on) + ", " + Str(sig.t_off) + "]");
  if (!std::isfinite(sig.severity)) Refuse(at + "severity", "must be finite, got " + Str(sig.severity));
  for (std::size_t k = 0; k < sig.terms.size(); ++k)
    CheckTerm(sig.terms[k], at + "terms[" + std::to_string(k) + "].");
}

// Philox4x32 constants (Salmon, Moraes, Dror, Shaw, "Parallel random numbers: as easy as 1, 2, 3").
constexpr std::uint32_t kPhiloxM0 = 0xD2511F53u;
constexpr std::uint32_t kPhiloxM1 = 0xCD9E8D57u;
constexpr std::uint32_t kPhiloxW0 = 0x9E3779B9u;  // golden ratio
constexpr std::uint32_t kPhiloxW1 = 0xBB67AE85u;  // sqrt(3) - 1

}  // namespace

std::array<std::uint32_t, 4> Philox4x32x10(std::array<std::uint32_t, 4> c,
                                           std::array<std::uint32_t, 2> key) {
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {
      key[0] += kPhiloxW0;
      key[1] += kPhiloxW1;
    }
    const std::uint64_t p0 = static_cast<std::uint64_t>(kPhiloxM0) * c[0];
    const std::uint64_t p1 = static_cast<std::uint64_t>(kPhiloxM1) * c[2];
    const auto hi0 = static_cast<std::uint32_t>(p0 >> 32), lo0 = static_cast<std::uint32_t>(p0);
    const auto hi1 = static_cast<std::uint32_t>(p1 >> 32), lo1 = static_cast<std::uint32_t>(p1);
    c = {hi1 ^ c[1] ^ key[0], lo1, hi0 ^ c[3] ^ key[1], lo0};
  }
  return c;
}

double FaultModel::StandardNormal(std::uint64_t seed, std::uint64_t stream, std::int64_t k) {
  const auto uk = static_cast<std::uint64_t>(k);
  const auto w = Philox4x32x10({static_cast<std::uint32_t>(uk), static_cast<std::uint32_t>(uk >> 32),
                                static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32)},
                               {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)});
  // 53-bit uniforms on the open interval (0, 1): the +0.5 keeps log() finite.
  const std::uint64_t b1 = ((static_cast<std::uint64_t>(w[0]) << 32) | w[1]) >> 11;
  const std::uint64_t b2 = ((static_cast<std::uint64_t>(w[2]) << 32) | w[3]) >> 11;
  constexpr double kTwoPowMinus53 = 1.0 / 9007199254740992.0;
  const double u1 = (static_cast<double>(b1) + 0.5) * kTwoPowMinus53;
  const double u2 = (static_cast<double>(b2) + 0.5) * kTwoPowMinus53;
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  // Box-Muller; the sine partner is dropped so the sample depends on (seed, stream, k) alone.
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

FaultModel::FaultModel(std::vector<FaultSignal> signals, std::uint64_t seed, double sample_period)
    : signals_(std::move(signals)), seed_(seed), sample_period_(sample_period) {
  if (!std::isfinite(sample_period_) || sample_period_ <= 0.0)
    Refuse("sample_period", "must be finite and > 0, got " + Str(sample_period_));
  int max_robot = 0;
  for (std::size_t s = 0; s < signals_.size(); ++s) {
    CheckSignal(signals_[s], s);
    max_robot = std::max(max_robot, signals_[s].robot);
  }

  by_robot_.assign(max_robot + 1, {});
  offset_.assign(signals_.size(), 0.0);
  slope_.assign(signals_.size(), 0.0);
  for (std::size_t s = 0; s < signals_.size(); ++s) {
    by_robot_[signals_[s].robot].push_back(static_cast<int>(s));
    // Summed in term order, exactly as TermsValue does, so AddTo and Value agree to the bit.
    for (const FaultTerm& term : signals_[s].terms) {
      if (term.kind == FaultTerm::Kind::kConstant) offset_[s] += term.b;
      if (term.kind == FaultTerm::Kind::kRamp) {
        offset_[s] += term.b;
        slope_[s] += term.a;
      }
    }
  }
  // Inactive until BeginSegment: a missing call adds nothing rather than reading garbage.
  active_.assign(signals_.size(), 0);
  noise_.assign(signals_.size(), 0.0);
}

double FaultModel::TermsValue(const FaultSignal& sig, double t, std::int64_t k) const {
  double offset = 0.0, slope = 0.0, noise = 0.0;
  for (const FaultTerm& term : sig.terms) {
    switch (term.kind) {
      case FaultTerm::Kind::kConstant:
        offset += term.b;
        break;
      case FaultTerm::Kind::kRamp:
        offset += term.b;
        slope += term.a;
        break;
      case FaultTerm::Kind::kNoise:
        noise += term.mean + term.sigma * StandardNormal(seed_, term.stream, k);
        break;
    }
  }
  return (offset + slope * t) + noise;
}

double FaultModel::Value(int s, double t) const {
  if (s < 0 || s >= static_cast<int>(signals_.size())) {
    throw InputError("FaultModel::Value", "s", "signal index " + std::to_string(s) + " is out of range 0.." +
                                                   std::to_string(static_cast<int>(signals_.size()) - 1));
  }
  const FaultSignal& sig = signals_[s];
  if (!(sig.t_on <= t && t <= sig.t_off)) return 0.0;
  return sig.severity * TermsValue(sig, t, SampleIndex(t, sample_period_));
}

std::vector<double> FaultModel::Discontinuities(double t0, double t1) const {
  CheckRange(t0, t1, "Discontinuities");
  if (!(t0 < t1)) return {};
  // Inside means more than Tolerance away from both ends, so a restart at a grid time does not
  // report that same time again, shifted by rounding.
  auto inside = [&](double t) {
    return (t0 == -INFINITY || t - t0 > Tolerance(t0)) && (t1 == INFINITY || t1 - t > Tolerance(t1));
  };
  std::vector<Event> events;
  const double T = sample_period_;
  for (std::size_t s = 0; s < signals_.size(); ++s) {
    const FaultSignal& sig = signals_[s];
    if (inside(sig.t_on)) events.push_back({sig.t_on, true});
    if (std::isfinite(sig.t_off) && inside(sig.t_off)) events.push_back({sig.t_off, true});
    if (!HasNoise(sig)) continue;
    const double lo = std::max(sig.t_on, t0);
    const double hi = std::min(sig.t_off, t1);
    if (!(lo < hi)) continue;
    const std::string at = "signals[" + std::to_string(s) + "]";
    if (!std::isfinite(hi)) {
      throw InputError("FaultModel::Discontinuities", "[t0, t1]",
                       "must be bounded: " + at + " holds noise on a permanent window");
    }
    const double count = (hi - lo) / T;
    if (count > 1e9) {
      throw InputError("FaultModel::Discontinuities", "[t0, t1]",
                       "(" + Str(t0) + ", " + Str(t1) + ") would give " + at + " " + Str(count) +
                           " sample times; ask for a shorter range");
    }
    events.reserve(events.size() + static_cast<std::size_t>(count) + 2);
    // Sample times strictly inside the window (and the range); those within Tolerance of lo or hi
    // are the window ends or range ends themselves.
    for (std::int64_t k = SampleIndex(lo, T) + 1;; ++k) {
      const double tk = static_cast<double>(k) * T;
      if (!(hi - tk > Tolerance(hi))) break;
      if (tk - lo > Tolerance(lo)) events.push_back({tk, false});
    }
  }
  return SortedUnique(std::move(events));
}

std::vector<double> FaultModel::WindowCloseTimes(double t0, double t1) const {
  CheckRange(t0, t1, "WindowCloseTimes");
  std::vector<Event> events;
  for (const FaultSignal& sig : signals_) {
    if (std::isfinite(sig.t_off) && t0 <= sig.t_off && sig.t_off <= t1) events.push_back({sig.t_off, true});
  }
  return SortedUnique(std::move(events));
}

std::vector<double> FaultModel::WindowOpenTimes(double t0, double t1) const {
  CheckRange(t0, t1, "WindowOpenTimes");
  std::vector<Event> events;
  for (const FaultSignal& sig : signals_) {
    if (t0 <= sig.t_on && sig.t_on <= t1) events.push_back({sig.t_on, true});
  }
  return SortedUnique(std::move(events));
}

void FaultModel::BeginSegment(double ta, double tb) {
  assert(ta <= tb && "BeginSegment: ta must be <= tb");
  // The midpoint lies strictly inside a segment that holds no discontinuity, so activity and the
  // noise sample are those of the open interval, whatever the boundary values are.
  const double m = 0.5 * (ta + tb);
  const std::int64_t k = SampleIndex(m, sample_period_);
  for (std::size_t s = 0; s < signals_.size(); ++s) {
    const FaultSignal& sig = signals_[s];
    const bool on = sig.t_on <= m && m <= sig.t_off;
    active_[s] = on ? 1 : 0;
    double noise = 0.0;
    if (on) {
      for (const FaultTerm& term : sig.terms) {
        if (term.kind == FaultTerm::Kind::kNoise) {
          noise += term.mean + term.sigma * StandardNormal(seed_, term.stream, k);
        }
      }
      // A segment carrying held noise must lie within one sample period.
      assert(!HasNoise(sig) || tb - ta <= sample_period_ * (1.0 + 1e-9) + Tolerance(tb));
    }
    noise_[s] = noise;
  }
  segment_set_ = true;
}

void FaultModel::AddTo(int robot, double t, double* xdot) const {
  assert(segment_set_ && "FaultModel::AddTo called before BeginSegment");
  assert(robot >= 1);
  if (robot < 1 || robot >= static_cast<int>(by_robot_.size())) return;
  for (int s : by_robot_[robot]) {
    if (!active_[s]) continue;
    const FaultSignal& sig = signals_[s];
    xdot[sig.component] += sig.severity * ((offset_[s] + slope_[s] * t) + noise_[s]);
  }
}

}  // namespace concord
