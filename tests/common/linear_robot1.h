// Robot 1 of the paper under law "none", computed outside concord: it hears the leader only (the
// chain), u_1 = K_1 eta_1 = K_1 (x_1 - x_0 - d_1) with K_1 = -B_1^T P_1 (the printed P_1), so
// w = (x_0, x_1, 1) is linear, w' = M w, with M constant between the fault's switching times.
// Integrals of squares by Van Loan (int_0^h e^{M^T s} C^T C e^{M s} ds = F22^T F12 of
// exp([[-M^T, C^T C], [0, M]] h), on sub-intervals of 0.1 s); integrals of absolute values and
// the peak of |u| by the trapezoid rule / a maximum on the exact states every `h` s.
#pragma once

#include <cmath>
#include <tuple>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "paper_agent.h"

namespace concord_test {

struct Robot1Integrals {
  double ise_v = 0, iae_v = 0;  // of v_x1 - v_x0
  double ise_p = 0, iae_p = 0;  // of p_x1 - p_x0 - d_x1
  double energy = 0;            // of |u_1|^2
  double peak_u = 0;            // max |u_1| on the grid
};

// pieces: (t0, t1, f) with f the fault added to x_1' on [t0, t1). Leader mass 0.1, u_0 = (1, 0),
// robot 1 mass 0.2, d_1 = (-20, 0, 0, 0), every state at rest in formation at t = 0.
inline Robot1Integrals LinearRobot1(const std::vector<std::tuple<double, double, Eigen::Vector4d>>& pieces,
                                    double h = 1e-4) {
  const double m0 = 0.1, m1 = 0.2;
  Eigen::Matrix4d P1;  // data/paper/published_gains.yaml, robot 1, as printed
  P1 << 0.0406, 0, 0.0338, 0, 0, 0.0373, 0, 0.0677, 0.0338, 0, 0.4082, 0, 0, 0.0135, 0, 0.0731;
  const auto A = PaperA;
  const auto B = PaperB;
  const Eigen::Matrix<double, 2, 4> K1 = -B(m1).transpose() * P1;
  const Eigen::Vector4d d1(-20, 0, 0, 0);
  // outputs as rows of w: v_x1 - v_x0, p_x1 - p_x0 - d_x1, u_1 (two rows)
  Eigen::MatrixXd Cv = Eigen::MatrixXd::Zero(1, 9), Cp = Cv, Cu = Eigen::MatrixXd::Zero(2, 9);
  Cv(0, 2) = -1.0, Cv(0, 6) = 1.0;
  Cp(0, 0) = -1.0, Cp(0, 4) = 1.0, Cp(0, 8) = -d1(0);
  Cu.block(0, 4, 2, 4) = K1;
  Cu.block(0, 0, 2, 4) = -K1;
  Cu.block(0, 8, 2, 1) = -K1 * d1;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(9);
  w.segment(4, 4) = d1;
  w(8) = 1.0;
  Robot1Integrals out;
  for (const auto& [t0, t1, f] : pieces) {
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(9, 9);
    M.block(0, 0, 4, 4) = A(m0);
    M.block(0, 8, 4, 1) = B(m0) * Eigen::Vector2d(1, 0);
    M.block(4, 4, 4, 4) = A(m1) + B(m1) * K1;
    M.block(4, 0, 4, 4) = -B(m1) * K1;
    M.block(4, 8, 4, 1) = -B(m1) * K1 * d1 + f;
    // Van Loan over sub-intervals of at most 0.1 s: exp(-M^T h) grows like e^{h max|Re lambda|},
    // which over a whole piece (10 / s over 30 s) would overflow
    auto van_loan = [&](const Eigen::MatrixXd& C) {
      const int parts = static_cast<int>(std::ceil((t1 - t0) / 0.1));
      const double hs = (t1 - t0) / parts;
      Eigen::MatrixXd V = Eigen::MatrixXd::Zero(18, 18);
      V.block(0, 0, 9, 9) = -M.transpose();
      V.block(0, 9, 9, 9) = C.transpose() * C;
      V.block(9, 9, 9, 9) = M;
      const Eigen::MatrixXd E = (V * hs).exp();
      const Eigen::MatrixXd W = E.block(9, 9, 9, 9).transpose() * E.block(0, 9, 9, 9), F = E.block(9, 9, 9, 9);
      double sum = 0.0;
      Eigen::VectorXd x = w;
      for (int k = 0; k < parts; ++k) {
        sum += x.dot(W * x);
        x = F * x;
      }
      return sum;
    };
    out.ise_v += van_loan(Cv);
    out.ise_p += van_loan(Cp);
    out.energy += van_loan(Cu);
    const int steps = static_cast<int>(std::lround((t1 - t0) / h));
    const double dt = (t1 - t0) / steps;
    const Eigen::MatrixXd step = (M * dt).exp();
    Eigen::VectorXd v = w;
    for (int k = 0; k < steps; ++k) {
      const Eigen::VectorXd next = step * v;
      out.iae_v += 0.5 * dt * (std::abs((Cv * v)(0)) + std::abs((Cv * next)(0)));
      out.iae_p += 0.5 * dt * (std::abs((Cp * v)(0)) + std::abs((Cp * next)(0)));
      out.peak_u = std::max(out.peak_u, (Cu * v).norm());
      v = next;
    }
    out.peak_u = std::max(out.peak_u, (Cu * v).norm());
    w = (M * (t1 - t0)).exp() * w;
  }
  return out;
}

}  // namespace concord_test
