// Additive fault signals f_i(t) on closed time windows, with a severity factor.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace concord {

struct FaultTerm {
  enum class Kind { kConstant, kRamp, kNoise };
  Kind kind = Kind::kConstant;
  double a = 0.0;  // ramp slope (kRamp): value a*t + b
  double b = 0.0;  // constant value (kConstant) or ramp offset (kRamp)
  double sigma = 0.0;  // kNoise: standard deviation
  double mean = 0.0;   // kNoise: mean
  std::uint64_t stream = 0;  // kNoise: terms with one stream share their samples
};

// One state component of one robot. Active on the closed window [t_on, t_off]; t_off may be +inf.
struct FaultSignal {
  int robot = 1;       // 1..N
  int component = 2;   // index into x_i (2 = v_x for the double integrator)
  double t_on = 0.0;
  double t_off = std::numeric_limits<double>::infinity();
  double severity = 1.0;  // multiplies every term, noise included
  std::vector<FaultTerm> terms;
};

// White noise is zero-order held over sample periods k*T <= t < (k+1)*T of a global grid, and its
// value is a function of (seed, stream, k) only: independent of steps, call order and threads.
class FaultModel {
 public:
  FaultModel() = default;
  FaultModel(std::vector<FaultSignal> signals, std::uint64_t seed, double sample_period);

  const std::vector<FaultSignal>& signals() const { return signals_; }
  std::uint64_t seed() const { return seed_; }
  double sample_period() const { return sample_period_; }

  // Sorted unique discontinuity times in (t0, t1): window ends, and every sample time inside a
  // window that holds noise.
  std::vector<double> Discontinuities(double t0, double t1) const;
  // Times at which a window closes, in [t0, t1] (phase starts for convergence times).
  std::vector<double> WindowCloseTimes(double t0, double t1) const;
  std::vector<double> WindowOpenTimes(double t0, double t1) const;

  // Selects the piece active on the open interval (ta, tb), which must hold no discontinuity:
  // each signal's activity and noise sample are decided at the midpoint m = (ta + tb) / 2
  // (active when t_on <= m <= t_off, sample k = floor(m / T)), never at a boundary. Must be called
  // before AddTo (until then AddTo adds nothing, and asserts in debug builds). Not thread-safe:
  // one FaultModel per running simulation.
  void BeginSegment(double ta, double tb);
  // Adds robot i's faults at time t (within the current segment) into xdot (the state derivative):
  // xdot[component] += severity * (constants + ramps(t) + held noise). Does not allocate.
  void AddTo(int robot, double t, double* xdot) const;

  // Value of signal s at t with the closed-window definition (for plots and tests): active when
  // t_on <= t <= t_off; noise sample k = floor(t / T).
  double Value(int s, double t) const;

  // Standard normal sample of a counter-based generator: Philox4x32-10 with key = seed and
  // counter = (k, stream), two 53-bit uniforms in (0, 1), Box-Muller. A pure function.
  static double StandardNormal(std::uint64_t seed, std::uint64_t stream, std::int64_t k);

 private:
  double TermsValue(const FaultSignal& sig, double t, std::int64_t k) const;
  std::vector<FaultSignal> signals_;
  std::uint64_t seed_ = 0;
  double sample_period_ = 1e-3;
  std::vector<std::vector<int>> by_robot_;  // signal indices per robot (index robot)
  std::vector<char> active_;                // per signal, for the current segment
  std::vector<double> noise_;               // per signal: summed held noise for the segment
  std::vector<double> offset_;              // per signal: sum of constant values and ramp offsets
  std::vector<double> slope_;               // per signal: sum of ramp slopes
  bool segment_set_ = false;                // BeginSegment has been called
};

// The Philox4x32-10 block function (Salmon et al., SC'11): 10 rounds, the Random123 word order.
std::array<std::uint32_t, 4> Philox4x32x10(std::array<std::uint32_t, 4> counter,
                                           std::array<std::uint32_t, 2> key);

}  // namespace concord
