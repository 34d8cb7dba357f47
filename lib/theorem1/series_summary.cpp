#include "lib/theorem1/series_summary.h"

#include <algorithm>

#include "lib/theorem1/eq14_step_norm.h"

namespace concord {

SeriesSummary Summarise(const LyapunovSeries& L, const BoundSeries& B) {
  SeriesSummary m;
  m.vdot_samples = L.t.size();
  for (std::size_t k = 0; k < L.t.size(); ++k) {
    if (L.Vdot[k] > m.vdot_max) {
      m.vdot_max = L.Vdot[k];
      m.vdot_max_t = L.t[k];
    }
    m.vdot_positive += L.Vdot[k] > 0;
    m.vdot_nonpositive += L.Vdot[k] <= 0;
  }
  m.bound_samples = B.t.size();
  for (std::size_t k = 0; k < B.t.size(); ++k) {
    if (B.margin[k] < m.margin_min) {
      m.margin_min = B.margin[k];
      m.margin_min_t = B.t[k];
    }
    m.margin_positive += B.margin[k] > 0;
    m.step14_inside += Step14Inside(B.step14[k]);
    m.step14_min = std::min(m.step14_min, B.step14[k]);
    m.step14_max = std::max(m.step14_max, B.step14[k]);
  }
  return m;
}

}  // namespace concord
