// The figures of V-dot (9) and of the bound (20) along a run: what verify's dynamic checks and the
// sweep's Lyapunov columns report.
#pragma once

#include <cmath>
#include <cstddef>

#include "lib/theorem1/eq09_lyapunov.h"
#include "lib/theorem1/eq20_bound.h"

namespace concord {

// Times are NaN for an empty series.
struct SeriesSummary {
  std::size_t vdot_samples = 0, vdot_positive = 0, vdot_nonpositive = 0;
  double vdot_max = -INFINITY, vdot_max_t = NAN;
  std::size_t bound_samples = 0, margin_positive = 0, step14_inside = 0;  // step14 inside (0, 1)
  double margin_min = INFINITY, margin_min_t = NAN;
  double step14_min = INFINITY, step14_max = 0.0;
};
SeriesSummary Summarise(const LyapunovSeries& L, const BoundSeries& B);

}  // namespace concord
