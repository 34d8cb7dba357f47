// Block Jacobi preconditioner for the Newton matrix I - gamma*J of an implicit method: J's entries
// whose row and column lie in the same block of a partition of the states (OdeSystem::StateBlocks),
// each block's I - gamma*J_b factored densely (LU with partial pivoting), solved block by block.
// Generic: it sees a CSC pattern and a block id per state, nothing of what the states mean.
#pragma once

#include <vector>

namespace concord::ode {

class BlockJacobi {
 public:
  // colptr/rowind: J's compressed sparse column pattern (n + 1 and nnz entries); block[k] in
  // [0, B) for each state k. Entries outside the diagonal blocks are dropped. Throws
  // InputError when the block ids are not a partition of 0..n-1 into B non-empty blocks.
  void Build(int n, const std::vector<int>& colptr, const std::vector<int>& rowind, const std::vector<int>& block);

  // Keeps J's diagonal blocks from its values (in the pattern's order).
  void Gather(const double* values);
  // Factors I - gamma*J_b for every block from the blocks last gathered; false when a pivot is
  // zero or not finite (the caller retries with a smaller step).
  bool Factor(double gamma);
  // z = (I - gamma*J_b)^{-1} r block by block; z may alias r.
  void Solve(const double* r, double* z) const;

  int size() const { return n_; }
  int blocks() const { return static_cast<int>(start_.size()) - 1; }
  int largest_block() const { return largest_; }

 private:
  int n_ = 0, largest_ = 0;
  std::vector<int> start_;   // block b's states are states_[start_[b] .. start_[b + 1])
  std::vector<int> states_;  // the states, block by block, ascending inside a block
  std::vector<int> matrix_;  // block b's s*s values (column-major) start at matrix_[b]
  std::vector<int> slot_;    // pattern entry k -> position in jb_, or -1 (outside the blocks)
  std::vector<double> jb_;   // the diagonal blocks of J
  std::vector<double> lu_;   // the factors of I - gamma*J_b, same layout
  std::vector<int> pivot_;   // row interchanges, start_ layout
  mutable std::vector<double> work_;
};

}  // namespace concord::ode
