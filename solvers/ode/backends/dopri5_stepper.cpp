#include "solvers/ode/backends/dopri5_stepper.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace concord::ode {
namespace {

// The Butcher tableau, each coefficient the correctly rounded quotient (as odeint computes them).
constexpr double a2 = 1.0 / 5.0, a3 = 3.0 / 10.0, a4 = 4.0 / 5.0, a5 = 8.0 / 9.0;
constexpr double b21 = 1.0 / 5.0;
constexpr double b31 = 3.0 / 40.0, b32 = 9.0 / 40.0;
constexpr double b41 = 44.0 / 45.0, b42 = -56.0 / 15.0, b43 = 32.0 / 9.0;
constexpr double b51 = 19372.0 / 6561.0, b52 = -25360.0 / 2187.0, b53 = 64448.0 / 6561.0,
                 b54 = -212.0 / 729.0;
constexpr double b61 = 9017.0 / 3168.0, b62 = -355.0 / 33.0, b63 = 46732.0 / 5247.0,
                 b64 = 49.0 / 176.0, b65 = -5103.0 / 18656.0;
constexpr double c1 = 35.0 / 384.0, c3 = 500.0 / 1113.0, c4 = 125.0 / 192.0,
                 c5 = -2187.0 / 6784.0, c6 = 11.0 / 84.0;
// The fifth-order weights minus the fourth-order ones (k7's fifth-order weight is 0).
constexpr double dc1 = c1 - 5179.0 / 57600.0, dc3 = c3 - 7571.0 / 16695.0,
                 dc4 = c4 - 393.0 / 640.0, dc5 = c5 - -92097.0 / 339200.0,
                 dc6 = c6 - 187.0 / 2100.0, dc7 = -1.0 / 40.0;

constexpr int kStepperOrder = 5, kErrorOrder = 4;

}  // namespace

bool AllFiniteVector(const double* v, int n) {
  // x - x is 0 for finite x and NaN for an infinity or a NaN; the sum of a block is then NaN.
  using V2 = double __attribute__((vector_size(16)));
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    V2 a, b, c, d;
    std::memcpy(&a, v + i, sizeof a);
    std::memcpy(&b, v + i + 2, sizeof b);
    std::memcpy(&c, v + i + 4, sizeof c);
    std::memcpy(&d, v + i + 6, sizeof d);
    const V2 s = ((a - a) + (b - b)) + ((c - c) + (d - d));
    if (!(s[0] == 0.0 && s[1] == 0.0)) return false;
  }
  for (; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

void Dopri5Stepper::Resize(int size, int read) {
  size_ = size;
  read_ = read;
  for (auto* v : {&x_[0], &x_[1], &dx_[0], &dx_[1], &xt_, &k2_, &k3_, &k4_, &k5_, &k6_})
    v->assign(size, 0.0);
}

void Dopri5Stepper::Initialize(const double* x, double t, double dt) {
  if (x != x_[cur_].data()) std::copy(x, x + size_, x_[cur_].begin());
  t_ = t;
  dt_ = dt;
  deriv_ok_ = false;
}

Dopri5Stepper::Outcome Dopri5Stepper::DoStep(Rhs& f) {
  Outcome out;
  if (!deriv_ok_) {
    if (!f(t_, x_[cur_].data(), dx_[cur_].data())) {
      out.kind = Outcome::Kind::kEvaluationFailed;
      out.t_fail = t_;
      return out;
    }
    deriv_ok_ = true;
  }
  t_old_ = t_;
  for (int trials = 0;; ++trials) {
    Trial r = Trial::kRejected;
    // A step above the limit is a rejected trial that sets the limit (odeint's
    // check_step_size_limit, with its absolute epsilon).
    const bool within = max_dt_ == 0.0 || (dt_ > 0.0 ? dt_ - max_dt_ : max_dt_ - dt_) <=
                                              std::numeric_limits<double>::epsilon();
    if (!within) {
      dt_ = max_dt_;
    } else {
      r = TryStep(f, out.t_fail);
      if (r == Trial::kEvaluationFailed) {
        out.kind = Outcome::Kind::kEvaluationFailed;
        return out;
      }
    }
    if (trials >= kMaxTrials) {
      out.kind = Outcome::Kind::kTooManyTrials;
      return out;
    }
    if (r == Trial::kAccepted) break;
  }
  cur_ = 1 - cur_;
  out.t_old = t_old_;
  out.t_new = t_;
  return out;
}

namespace {

// The stage states, each in one pass as odeint's scale_sum builds it: x + (h b_s1) k1 +
// (h b_s2) k2 + ..., added left to right. Restrict-qualified so that the compiler vectorises them
// (each element's arithmetic stays the same).
using In = const double* __restrict;
using Out = double* __restrict;

void Stage(int n, Out xt, In x, double p1, In k1) {
  for (int i = 0; i < n; ++i) xt[i] = x[i] + p1 * k1[i];
}
void Stage(int n, Out xt, In x, double p1, In k1, double p2, In k2) {
  for (int i = 0; i < n; ++i) xt[i] = x[i] + p1 * k1[i] + p2 * k2[i];
}
void Stage(int n, Out xt, In x, double p1, In k1, double p2, In k2, double p3, In k3) {
  for (int i = 0; i < n; ++i) xt[i] = x[i] + p1 * k1[i] + p2 * k2[i] + p3 * k3[i];
}
void Stage(int n, Out xt, In x, double p1, In k1, double p2, In k2, double p3, In k3, double p4,
           In k4) {
  for (int i = 0; i < n; ++i) xt[i] = x[i] + p1 * k1[i] + p2 * k2[i] + p3 * k3[i] + p4 * k4[i];
}
void Stage(int n, Out xt, In x, double p1, In k1, double p2, In k2, double p3, In k3, double p4,
           In k4, double p5, In k5) {
  for (int i = 0; i < n; ++i)
    xt[i] = x[i] + p1 * k1[i] + p2 * k2[i] + p3 * k3[i] + p4 * k4[i] + p5 * k5[i];
}

// Two lanes of doubles (SSE2, the baseline of x86-64) for the loops the compiler does not
// vectorise by itself: those that also reduce (a finiteness flag, the max norm). Each element's
// arithmetic is the scalar one.
using V2 = double __attribute__((vector_size(16)));
using M2 = long long __attribute__((vector_size(16)));

V2 Load(const double* p) {
  V2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
void Store(double* p, V2 v) { std::memcpy(p, &v, sizeof v); }
V2 Abs(V2 v) { return reinterpret_cast<V2>(reinterpret_cast<M2>(v) & 0x7fffffffffffffffLL); }

// The new state (fifth order), and in the same pass the error estimate's terms without k7's
// (odeint's xerr adds k7's term last) into e; whether every new component is finite (x - x is 0
// for finite x, NaN otherwise, and a sum of such terms is 0 or NaN in any order).
bool NewState(int n, Out xn, Out e, In x, In k1, In k3, In k4, In k5, In k6, double h) {
  const double p1 = h * c1, p3 = h * c3, p4 = h * c4, p5 = h * c5, p6 = h * c6;
  const double e1 = h * dc1, e3 = h * dc3, e4 = h * dc4, e5 = h * dc5, e6 = h * dc6;
  V2 zero = {0.0, 0.0};
  int i = 0;
  for (; i + 2 <= n; i += 2) {
    const V2 a1 = Load(k1 + i), a3 = Load(k3 + i), a4 = Load(k4 + i), a5 = Load(k5 + i),
             a6 = Load(k6 + i);
    const V2 v = Load(x + i) + p1 * a1 + p3 * a3 + p4 * a4 + p5 * a5 + p6 * a6;
    Store(xn + i, v);
    Store(e + i, e1 * a1 + e3 * a3 + e4 * a4 + e5 * a5 + e6 * a6);
    zero += v - v;
  }
  bool finite = zero[0] == 0.0 && zero[1] == 0.0;
  for (; i < n; ++i) {
    xn[i] = x[i] + p1 * k1[i] + p3 * k3[i] + p4 * k4[i] + p5 * k5[i] + p6 * k6[i];
    e[i] = e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i];
    finite &= std::isfinite(xn[i]);
  }
  return finite;
}

// Odeint's default_error_checker: max over i of |err_i| / (atol + rtol (|x_i| + |h| |k1_i|)),
// with err_i = partial_i + (h dc7) k7_i, a NaN term ignored as std::max(m, NaN) ignores it. The
// max of two lanes is the max of all terms: every term is >= +0 or NaN, and max is exact.
double ErrorNorm(int n, In partial, In x, In k1, In k7, double h, double atol, double rtol) {
  const double e7 = h * dc7, ah = std::fabs(h);
  V2 m = {0.0, 0.0};
  int i = 0;
  for (; i + 2 <= n; i += 2) {
    const V2 e = Abs(Load(partial + i) + e7 * Load(k7 + i)) /
                 (atol + rtol * (Abs(Load(x + i)) + ah * Abs(Load(k1 + i))));
    m = m < e ? e : m;
  }
  double r = m[0] < m[1] ? m[1] : m[0];
  for (; i < n; ++i) {
    const double e = std::fabs(partial[i] + e7 * k7[i]) /
                     (atol + rtol * (std::fabs(x[i]) + ah * std::fabs(k1[i])));
    if (r < e) r = e;
  }
  return r;
}

}  // namespace

// One trial step of size dt_ from (t_, x) with k1 = f(t_, x). The stage states are built over the
// components f reads (odeint built them whole; the quadratures' part was never read).
Dopri5Stepper::Trial Dopri5Stepper::TryStep(Rhs& f, double& t_fail) {
  const int n = size_, m = read_;
  const double h = dt_, t = t_;
  const double* x = x_[cur_].data();
  const double* k1 = dx_[cur_].data();
  double* xn = x_[1 - cur_].data();
  double* k7 = dx_[1 - cur_].data();
  double* xt = xt_.data();
  double *k2 = k2_.data(), *k3 = k3_.data(), *k4 = k4_.data(), *k5 = k5_.data(),
         *k6 = k6_.data();
  auto eval = [&](double ts, const double* xs, double* k) {
    if (f(ts, xs, k)) return true;
    t_fail = ts;
    return false;
  };
  Stage(m, xt, x, h * b21, k1);
  if (!eval(t + h * a2, xt, k2)) return Trial::kEvaluationFailed;
  Stage(m, xt, x, h * b31, k1, h * b32, k2);
  if (!eval(t + h * a3, xt, k3)) return Trial::kEvaluationFailed;
  Stage(m, xt, x, h * b41, k1, h * b42, k2, h * b43, k3);
  if (!eval(t + h * a4, xt, k4)) return Trial::kEvaluationFailed;
  Stage(m, xt, x, h * b51, k1, h * b52, k2, h * b53, k3, h * b54, k4);
  if (!eval(t + h * a5, xt, k5)) return Trial::kEvaluationFailed;
  Stage(m, xt, x, h * b61, k1, h * b62, k2, h * b63, k3, h * b64, k4, h * b65, k5);
  if (!eval(t + h, xt, k6)) return Trial::kEvaluationFailed;
  // k2 is free now: neither the error nor the interpolant uses it.
  finite_ = NewState(n, xn, k2, x, k1, k3, k4, k5, k6, h);
  if (!eval(t + h, xn, k7)) return Trial::kEvaluationFailed;
  const double err = ErrorNorm(n, k2, x, k1, k7, h, atol_, rtol_);
  if (err > 1.0) {
    dt_ = Decrease(h, err);
    return Trial::kRejected;
  }
  t_ += h;
  dt_ = Increase(h, err);
  return Trial::kAccepted;
}

// Odeint's default_step_adjuster.
double Dopri5Stepper::Decrease(double dt, double err) const {
  dt *= std::max(0.9 * std::pow(err, -1.0 / (kErrorOrder - 1)), 0.2);
  if (max_dt_ != 0.0) dt = dt > 0.0 ? std::min(dt, max_dt_) : std::max(dt, max_dt_);
  return dt;
}

double Dopri5Stepper::Increase(double dt, double err) const {
  if (err < 0.5) {
    err = std::max(std::pow(5.0, -static_cast<double>(kStepperOrder)), err);
    dt *= 0.9 * std::pow(err, -1.0 / kStepperOrder);
    if (max_dt_ != 0.0) dt = dt > 0.0 ? std::min(dt, max_dt_) : std::max(dt, max_dt_);
  }
  return dt;
}

// Hairer, Norsett & Wanner's continuous extension (I, II.6), with odeint's polynomials.
void Dopri5Stepper::CalcState(double t, double* y, int head, double* q) const {
  const double dt = t_ - t_old_;
  const double theta = (t - t_old_) / dt;
  const double X1 = 5.0 * (2558722523.0 - 31403016.0 * theta) / 11282082432.0;
  const double X3 = 100.0 * (882725551.0 - 15701508.0 * theta) / 32700410799.0;
  const double X4 = 25.0 * (443332067.0 - 31403016.0 * theta) / 1880347072.0;
  const double X5 = 32805.0 * (23143187.0 - 3489224.0 * theta) / 199316789632.0;
  const double X6 = 55.0 * (29972135.0 - 7076736.0 * theta) / 822651844.0;
  const double X7 = 10.0 * (7414447.0 - 829305.0 * theta) / 29380423.0;
  const double theta_m_1 = theta - 1.0;
  const double theta_sq = theta * theta;
  const double A = theta_sq * (3.0 - 2.0 * theta);
  const double B = theta_sq * theta_m_1;
  const double C = theta_sq * theta_m_1 * theta_m_1;
  const double D = theta * theta_m_1 * theta_m_1;
  const double p1 = dt * (A * c1 - C * X1 + D);
  const double p3 = dt * (A * c3 + C * X3);
  const double p4 = dt * (A * c4 - C * X4);
  const double p5 = dt * (A * c5 + C * X5);
  const double p6 = dt * (A * c6 - C * X6);
  const double p7 = dt * (B + C * X7);
  const double* x = x_[1 - cur_].data();
  const double* k1 = dx_[1 - cur_].data();
  const double* k7 = dx_[cur_].data();
  const double *k3 = k3_.data(), *k4 = k4_.data(), *k5 = k5_.data(), *k6 = k6_.data();
  auto at = [&](int i) {
    return x[i] + p1 * k1[i] + p3 * k3[i] + p4 * k4[i] + p5 * k5[i] + p6 * k6[i] + p7 * k7[i];
  };
  for (int i = 0; i < head; ++i) y[i] = at(i);
  for (int i = head; i < size_; ++i) q[i - head] = at(i);
}

}  // namespace concord::ode
