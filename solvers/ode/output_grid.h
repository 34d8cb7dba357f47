// The driver's time bookkeeping: when two times are the same, where a piece's segments end, and
// the output grid of a piece.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "solvers/ode/integrator.h"

namespace concord::ode::detail {

// Times closer than this are the same time: breakpoints within it of each other or of t0/t1 are
// merged, and output times within it of a segment end belong to that segment.
double TimeTolerance(double t0, double t1);

// Throws InputError when the problem itself is malformed (times, sizes; DimensionError for y0).
void CheckProblem(const OdeSystem& system, double t0, double t1, const std::vector<double>& y0);

// t0 = ends[0] < ends[1] < ... < ends.back() = t1: the system's breakpoints, sorted, de-duplicated,
// with non-finite ones, ones outside (t0, t1) and ones within TimeTolerance of a neighbour dropped.
// When t1 == t0 the result is {t0}.
std::vector<double> SegmentEnds(const OdeSystem& system, double t0, double t1);

// The output grid origin + k*dt on [t0, t1]: the regular points below t1 - tolerance (the one at
// t0 only when at_t0), then t1 exactly when at_t1, or else the grid point at t1 if there is one.
class OutputGrid {
 public:
  OutputGrid(double origin, double t0, double t1, double dt, bool at_t0, bool at_t1);
  bool Done() const { return k_ >= end_ + (has_final_ ? 1 : 0); }
  // Time of the pending output point; only when !Done().
  double Next() const { return k_ == end_ ? final_ : origin_ + static_cast<double>(k_) * dt_; }
  void Advance() { ++k_; }
  // A piece stopped at an event t gives the grid points up to t + this; the piece restarted at t
  // (at_t0 = false) starts above it. One formula for both, so no point is lost or repeated.
  static double BoundaryTolerance(double dt, double t) {
    return std::max(1e-9 * dt, 8.0 * std::numeric_limits<double>::epsilon() * std::fabs(t));
  }

 private:
  double origin_, dt_;
  long k_ = 0;    // pending grid index
  long end_ = 0;  // one past the last regular index; index end_ is the final point
  bool has_final_ = false;
  double final_ = 0.0;
};

}  // namespace concord::ode::detail
