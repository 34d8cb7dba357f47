#include "lib/network.h"

#include <cmath>
#include <cstring>

namespace concord {

PlatoonSystem::PlatoonSystem(const Platoon& platoon, ControlLaw& law)
    : p_(platoon),
      law_(law),
      faults_(platoon.faults),
      N_(static_cast<int>(platoon.followers.size())),
      n_(platoon.leader.n()),
      m_(platoon.leader.m()),
      na_(static_cast<int>(law.AdaptiveNames().size())) {
  size_ = n_ * (N_ + 1) + na_ * N_;
  leader_drift_ = p_.leader.B * p_.leader_u;
  xi_.assign(N_ * n_, 0.0);
  eta_.assign(N_ * n_, 0.0);
  u_.assign(N_ * m_, 0.0);
  zdot_.assign(N_ * na_, 0.0);
  last_y_.assign(size_, 0.0);
  peak_u_.assign(N_, 0.0);
  law_.Prepare(p_.followers, p_.leader);
}

std::vector<double> PlatoonSystem::InitialState() const {
  std::vector<double> y(size_, 0.0);
  for (int k = 0; k < n_; ++k) y[k] = p_.leader.x0(k);
  for (int i = 1; i <= N_; ++i) {
    const Agent& a = p_.followers[i - 1];
    for (int k = 0; k < n_; ++k) y[RobotOffset(i) + k] = a.x0(k);
    law_.InitialAdaptive(i, y.data() + AdaptiveOffset(i));
  }
  return y;
}

std::vector<double> PlatoonSystem::Breakpoints(double t0, double t1) const {
  return faults_.Discontinuities(t0, t1);
}

void PlatoonSystem::BeginSegment(double ta, double tb) {
  faults_.BeginSegment(ta, tb);
  cached_ = false;
}

void PlatoonSystem::Evaluate(double t, const double* y) {
  if (cached_ && t == last_t_ && std::memcmp(y, last_y_.data(), sizeof(double) * size_) == 0) return;
  const double* x0 = y;
  for (int i = 1; i <= N_; ++i) {
    const double* xi = y + RobotOffset(i);
    const Eigen::VectorXd& d = p_.followers[i - 1].offset;
    double* e = xi_.data() + (i - 1) * n_;
    for (int k = 0; k < n_; ++k) e[k] = xi[k] - x0[k] - d(k);
  }
  // eta_i = sum_j a_ij (xi_i - xi_j) + g_i xi_i
  for (int i = 1; i <= N_; ++i) {
    const double* ei = xi_.data() + (i - 1) * n_;
    double* h = eta_.data() + (i - 1) * n_;
    const double g = p_.graph.g(i);
    for (int k = 0; k < n_; ++k) h[k] = g * ei[k];
    for (const auto& nb : p_.graph.InNeighbours(i)) {
      const double* ej = xi_.data() + (nb.j - 1) * n_;
      for (int k = 0; k < n_; ++k) h[k] += nb.w * (ei[k] - ej[k]);
    }
  }
  RobotContext ctx;
  ctx.followers = N_;
  ctx.graph = &p_.graph;
  ctx.leader = &p_.leader;
  ctx.xi_all = xi_.data();
  ctx.x0 = x0;
  ctx.u0 = p_.leader_u.data();
  for (int i = 1; i <= N_; ++i) {
    ctx.i = i;
    ctx.agent = &p_.followers[i - 1];
    ctx.gains = &p_.gains.robots.at(i);
    ctx.x = y + RobotOffset(i);
    ctx.eta = eta_.data() + (i - 1) * n_;
    law_.Evaluate(ctx, y + AdaptiveOffset(i), u_.data() + (i - 1) * m_, zdot_.data() + (i - 1) * na_);
  }
  std::memcpy(last_y_.data(), y, sizeof(double) * size_);
  last_t_ = t;
  cached_ = true;
}

bool PlatoonSystem::Rhs(double t, const double* y, double* ydot) {
  Evaluate(t, y);
  Eigen::Map<const Eigen::VectorXd> x0(y, n_);
  Eigen::Map<Eigen::VectorXd> x0dot(ydot, n_);
  x0dot.noalias() = p_.leader.A * x0;
  x0dot += leader_drift_;
  for (int i = 1; i <= N_; ++i) {
    const Agent& a = p_.followers[i - 1];
    Eigen::Map<const Eigen::VectorXd> x(y + RobotOffset(i), n_);
    Eigen::Map<const Eigen::VectorXd> u(u_.data() + (i - 1) * m_, m_);
    Eigen::Map<Eigen::VectorXd> xdot(ydot + RobotOffset(i), n_);
    xdot.noalias() = a.A * x;
    xdot.noalias() += a.B * u;
    faults_.AddTo(i, t, ydot + RobotOffset(i));
  }
  if (na_ > 0) std::memcpy(ydot + AdaptiveOffset(1), zdot_.data(), sizeof(double) * N_ * na_);
  for (int k = 0; k < size_; ++k)
    if (!std::isfinite(ydot[k])) return false;
  return true;
}

bool PlatoonSystem::QuadratureRhs(double t, const double* y, double* qdot) {
  Evaluate(t, y);
  for (int i = 1; i <= N_; ++i) {
    const Agent& a = p_.followers[i - 1];
    const double ev = y[RobotOffset(i) + a.vx_index] - y[a.vx_index];
    const double ep = xi_[(i - 1) * n_ + a.px_index];
    double uu = 0.0;
    for (int k = 0; k < m_; ++k) uu += u_[(i - 1) * m_ + k] * u_[(i - 1) * m_ + k];
    double* q = qdot + kMetricCount * (i - 1);
    q[kIseV] = ev * ev;
    q[kIaeV] = std::abs(ev);
    q[kIseP] = ep * ep;
    q[kIaeP] = std::abs(ep);
    q[kEnergy] = uu;
  }
  for (int k = 0; k < kMetricCount * N_; ++k)
    if (!std::isfinite(qdot[k])) return false;
  return true;
}

const double* PlatoonSystem::Controls(double t, const double* y) {
  Evaluate(t, y);
  return u_.data();
}

void PlatoonSystem::OnStep(double t, const double* y) {
  Evaluate(t, y);
  for (int i = 0; i < N_; ++i) {
    double uu = 0.0;
    for (int k = 0; k < m_; ++k) uu += u_[i * m_ + k] * u_[i * m_ + k];
    const double nu = std::sqrt(uu);
    if (std::isfinite(nu) && nu > peak_u_[i]) peak_u_[i] = nu;
  }
}

}  // namespace concord
