#include "lib/model/agent.h"

#include <algorithm>

namespace concord {

Eigen::MatrixXd DoubleIntegratorA(double mass) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A(0, 2) = 1.0;
  A(1, 3) = 1.0;
  A(2, 2) = -1.0 / mass;
  A(3, 3) = -1.0 / mass;
  return A;
}

Eigen::MatrixXd DoubleIntegratorB(double mass) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4, 2);
  B(2, 0) = 1.0 / mass;
  B(3, 1) = 1.0 / mass;
  return B;
}

Agent DoubleIntegratorAgent(int id, double mass) {
  Agent a;
  a.id = id;
  a.mass = mass;
  a.A = DoubleIntegratorA(mass);
  a.B = DoubleIntegratorB(mass);
  a.x0 = Eigen::VectorXd::Zero(4);
  a.offset = Eigen::VectorXd::Zero(4);
  return a;
}

int ControllabilityRank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  Eigen::MatrixXd C(n, n * m);
  Eigen::MatrixXd block = B;
  for (int k = 0; k < n; ++k) {
    C.middleCols(k * m, m) = block;
    block = A * block;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(C);
  const auto& s = svd.singularValues();
  if (s.size() == 0 || s(0) == 0.0) return 0;
  const double tol = std::max(n, n * m) * s(0) * 1e-12;
  int rank = 0;
  for (int k = 0; k < s.size(); ++k) rank += s(k) > tol ? 1 : 0;
  return rank;
}

}  // namespace concord
