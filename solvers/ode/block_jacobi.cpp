#include "solvers/ode/block_jacobi.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "solvers/common/errors.h"

namespace concord::ode {

void BlockJacobi::Build(int n, const std::vector<int>& colptr, const std::vector<int>& rowind,
                        const std::vector<int>& block) {
  auto bad = [](const std::string& what) { throw InputError("integrator", "system.StateBlocks()", what); };
  if (static_cast<int>(block.size()) != n)
    bad("has " + std::to_string(block.size()) + " entries, expected one per state (" + std::to_string(n) + ")");
  int count = 0;
  for (int b : block) {
    if (b < 0 || b >= n) bad("block id " + std::to_string(b) + " out of range [0, " + std::to_string(n) + ")");
    count = std::max(count, b + 1);
  }
  n_ = n;
  start_.assign(count + 1, 0);
  for (int b : block) ++start_[b + 1];
  for (int b = 0; b < count; ++b) {
    if (start_[b + 1] == 0) bad("block " + std::to_string(b) + " is empty (ids must be 0..B-1, each used)");
    start_[b + 1] += start_[b];
  }
  // The states of each block in ascending order, and each state's block and place in it.
  states_.assign(n, 0);
  std::vector<int> fill(start_.begin(), start_.end() - 1), local(n);
  for (int k = 0; k < n; ++k) {
    local[k] = fill[block[k]] - start_[block[k]];
    states_[fill[block[k]]++] = k;
  }
  matrix_.assign(count + 1, 0);
  largest_ = 0;
  for (int b = 0; b < count; ++b) {
    const int s = start_[b + 1] - start_[b];
    largest_ = std::max(largest_, s);
    matrix_[b + 1] = matrix_[b] + s * s;
  }
  slot_.assign(rowind.size(), -1);
  for (int c = 0; c < n; ++c) {
    for (int k = colptr[c]; k < colptr[c + 1]; ++k) {
      const int r = rowind[k], b = block[c];
      if (block[r] != b) continue;
      const int s = start_[b + 1] - start_[b];
      slot_[k] = matrix_[b] + local[c] * s + local[r];
    }
  }
  jb_.assign(matrix_[count], 0.0);
  lu_.assign(matrix_[count], 0.0);
  pivot_.assign(n, 0);
  work_.assign(largest_, 0.0);
}

void BlockJacobi::Gather(const double* values) {
  // Entries the pattern repeats (none in a valid CSC pattern) would add up, as in J itself.
  std::fill(jb_.begin(), jb_.end(), 0.0);
  for (std::size_t k = 0; k < slot_.size(); ++k)
    if (slot_[k] >= 0) jb_[slot_[k]] += values[k];
}

bool BlockJacobi::Factor(double gamma) {
  const int count = blocks();
  for (int b = 0; b < count; ++b) {
    const int s = start_[b + 1] - start_[b];
    double* a = lu_.data() + matrix_[b];
    const double* j = jb_.data() + matrix_[b];
    for (int e = 0; e < s * s; ++e) a[e] = -gamma * j[e];
    for (int d = 0; d < s; ++d) a[d * s + d] += 1.0;
    int* piv = pivot_.data() + start_[b];
    // LU with partial pivoting, column by column (a is column-major: a[col * s + row]).
    for (int c = 0; c < s; ++c) {
      int p = c;
      for (int r = c + 1; r < s; ++r)
        if (std::abs(a[c * s + r]) > std::abs(a[c * s + p])) p = r;
      piv[c] = p;
      const double pv = a[c * s + p];
      if (pv == 0.0 || !std::isfinite(pv)) return false;
      if (p != c)
        for (int k = 0; k < s; ++k) std::swap(a[k * s + c], a[k * s + p]);
      for (int r = c + 1; r < s; ++r) a[c * s + r] /= pv;
      for (int k = c + 1; k < s; ++k) {
        const double f = a[k * s + c];
        if (f == 0.0) continue;
        for (int r = c + 1; r < s; ++r) a[k * s + r] -= a[c * s + r] * f;
      }
    }
  }
  return true;
}

void BlockJacobi::Solve(const double* r, double* z) const {
  const int count = blocks();
  double* w = work_.data();
  for (int b = 0; b < count; ++b) {
    const int s = start_[b + 1] - start_[b];
    const int* idx = states_.data() + start_[b];
    const double* a = lu_.data() + matrix_[b];
    const int* piv = pivot_.data() + start_[b];
    for (int k = 0; k < s; ++k) w[k] = r[idx[k]];
    // The factors hold whole-row interchanges (P A = L U): permute first, then substitute.
    for (int c = 0; c < s; ++c) std::swap(w[c], w[piv[c]]);
    for (int c = 0; c < s; ++c)
      for (int k = c + 1; k < s; ++k) w[k] -= a[c * s + k] * w[c];
    for (int c = s - 1; c >= 0; --c) {
      w[c] /= a[c * s + c];
      for (int k = 0; k < c; ++k) w[k] -= a[c * s + k] * w[c];
    }
    for (int k = 0; k < s; ++k) z[idx[k]] = w[k];
  }
}

}  // namespace concord::ode
