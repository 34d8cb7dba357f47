// Exact axis decoupling. With A = A1 ⊗ I_k, B Bᵀ = G1 ⊗ I_k and Q = Q1 ⊗ I_k (the state ordered
// (x, y, vx, vy): "interleaved"; or I_k ⊗ A1 etc. for (x, vx, y, vy)), the problem has an optimum
// P = P1 ⊗ I_k, and P1 solves the same problem for (A1, B1, Q1) with B1 B1ᵀ = G1: see the proof in
// axis_decoupling.cpp.
#pragma once

#include <optional>

#include <Eigen/Dense>

namespace concord::synthesis {

struct AxisBlocks {
  int copies = 1;
  bool interleaved = true;
  Eigen::MatrixXd A1, B1, Q1;
  Eigen::MatrixXd Expand(const Eigen::MatrixXd& P1) const;  // P1 ⊗ I_k in the original ordering
};

// Empty unless the structure holds exactly (entry by entry), for the largest such k >= 2.
std::optional<AxisBlocks> AxisDecoupling(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                         const Eigen::MatrixXd& Q);

}  // namespace concord::synthesis
