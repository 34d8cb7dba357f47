// A follower or leader: x' = A x + B u + f(t).
#pragma once

#include <Eigen/Dense>

namespace concord {

struct Agent {
  int id = 0;                 // 0: leader, 1..N: followers
  double mass = 0.0;          // > 0 when built from a mass (equation (3)); 0 when A, B were given
  Eigen::MatrixXd A, B;
  Eigen::VectorXd x0;         // initial state
  Eigen::VectorXd offset;     // formation offset d_i (zero for the leader)
  int px_index = 0;           // p_x within x (position error metrics)
  int vx_index = 2;           // v_x within x (Table 2's velocity error)
  int n() const { return static_cast<int>(A.rows()); }
  int m() const { return static_cast<int>(B.cols()); }
};

// The paper's equation (3): p' = v, m v' = -v + u, in the plane.
Eigen::MatrixXd DoubleIntegratorA(double mass);
Eigen::MatrixXd DoubleIntegratorB(double mass);
Agent DoubleIntegratorAgent(int id, double mass);

// Rank of the controllability matrix [B, AB, ..., A^{n-1}B] (SVD, relative tolerance).
int ControllabilityRank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

}  // namespace concord
