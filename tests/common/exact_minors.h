// Definiteness by determinant minors in exact rationals: an independent reference for the proofs
// of solvers/verified (no LDLᵀ, no symmetry used in the determinant).
#pragma once

#include <vector>

#include "solvers/verified/rational.h"

namespace concord_test {

using concord::verified::Rational;
using concord::verified::RationalMatrix;

// Determinant by Gaussian elimination over rationals (independent of LDLᵀ:
// no symmetry used, row pivoting on any nonzero entry).
inline Rational Det(RationalMatrix a) {
  const int n = a.rows();
  Rational det = 1;
  for (int k = 0; k < n; ++k) {
    int p = k;
    while (p < n && a(p, k).is_zero()) ++p;
    if (p == n) return 0;
    if (p != k) {
      for (int j = 0; j < n; ++j) std::swap(a(k, j), a(p, j));
      det = -det;
    }
    det *= a(k, k);
    for (int i = k + 1; i < n; ++i) {
      const Rational f = a(i, k) / a(k, k);
      for (int j = k; j < n; ++j) a(i, j) -= f * a(k, j);
    }
  }
  return det;
}

inline RationalMatrix Principal(const RationalMatrix& a, unsigned mask) {
  std::vector<int> idx;
  for (int i = 0; i < a.rows(); ++i)
    if (mask & (1u << i)) idx.push_back(i);
  RationalMatrix s(static_cast<int>(idx.size()), static_cast<int>(idx.size()));
  for (std::size_t i = 0; i < idx.size(); ++i)
    for (std::size_t j = 0; j < idx.size(); ++j) s(i, j) = a(idx[i], idx[j]);
  return s;
}

// Sylvester: ≻ 0 iff every leading principal minor > 0; ⪰ 0 iff every principal minor >= 0.
inline bool MinorsPd(const RationalMatrix& a) {
  for (int k = 1; k <= a.rows(); ++k)
    if (!(Det(Principal(a, (1u << k) - 1)) > 0)) return false;
  return true;
}
inline bool MinorsPsd(const RationalMatrix& a) {
  for (unsigned mask = 1; mask < (1u << a.rows()); ++mask)
    if (Det(Principal(a, mask)) < 0) return false;
  return true;
}


}  // namespace concord_test
