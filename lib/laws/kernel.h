// The followers' right-hand side in one sweep: xi, eta, the law, the drift, the adaptive states'
// derivatives and the finiteness check, robot after robot over one contiguous record per robot.
// A law supplies its part of the record and its formula (a "core", see below) and gets its
// LawKernel from MakeFusedKernel; docs/performance.md says why the records look as they do.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include "lib/laws/lanes.h"
#include "lib/laws/law.h"
#include "solvers/common/errors.h"

namespace concord {

namespace kernel_detail {

inline bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

}  // namespace kernel_detail

// A matrix into a record, column-major; the core reads it back with an Eigen::Map of fixed size
// (straight from the record: a copy into a matrix first would make the products' 16-byte loads
// wait on 8-byte stores).
inline double* PackMatrix(const Eigen::MatrixXd& M, double* out) {
  return std::copy(M.data(), M.data() + M.size(), out);
}

// The sweep over a network for one law. Core (the law's part) provides
//   static constexpr int kAdaptive;                     adaptive states per robot
//   int Slots() const;                                  doubles of its per-robot record
//   void Pack(int i, double* out) const;                robot i's record
//   void Evaluate(const double* rec, double g, const MatB& B, const Vec& x, const Vec& xi,
//                 const VecN& eta, const double* z, double* u, double* zdot, Each&& each);
// where each(f) calls f(xi_j, a_ij) for the in-neighbours j in the graph's order. Record of robot
// i: [degree, mode, g_i, last robot whose xi it needs] [the entries of A_i and B_i that differ
// between robots] [the core's record] [(a_ij, j) per in-neighbour] [a zero if that is odd]. The
// entries of A and B equal in every robot (the zeros and ones of a double integrator, say) are
// kept once, in a_ and b_.
//
// At n = 4, m = 2 a core may also evaluate two robots at once, one per SSE2 lane (PairCore below):
// two consecutive active robots then share one record, [degree_a, kPair, degree_b, last xi needed]
// [g, the varying entries of A and B, the core's record: robot a's and b's entries interleaved]
// [a's in-neighbours] [b's], 16-byte aligned, and every lane gets the bits of the one-robot path.
template <class Core>
concept PairCore = requires(const Core& c, const double* rec, const lanes::Lane* v, lanes::Lane* out) {
  { c.PairsOk() } -> std::convertible_to<bool>;  // this configuration has a two-lane formula
  c.EvaluatePair(rec, v, v, v, v, v, out, out);  // rec, B, x, xi, eta, z lanes; out: u, zdot
};

template <int Nn, int Mm, class Core>
class FusedKernel final : public LawKernel {
 public:
  FusedKernel(const NetworkStructure& net, Core core)
      : N_(net.followers), n_(net.n), m_(net.m), na_(net.na), core_(std::move(core)) {
    CONCORD_THROW_UNLESS(na_ == Core::kAdaptive, "the law's kernel and the network disagree on the adaptive states");
    a_.resize(n_, n_);
    b_.resize(n_, m_);
    h_.resize(n_);
    if constexpr (kLanes) pairs_ = net.pair_robots && core_.PairsOk();
    Build(net);
    CONCORD_THROW_UNLESS(reinterpret_cast<std::uintptr_t>(rec_.data()) % 16 == 0, "the kernel's records are not aligned");
  }

  // flatten: every product and the law's core inlined here (GCC left the 4 x 4 products as
  // calls). Eigen's packet stores may alias any memory, so whatever the loop reads from p or from
  // the members would be reloaded after each of them: it reads locals instead.
  __attribute__((flatten)) bool Sweep(const NetworkPass& p) override {
    using VecN = Eigen::Matrix<double, Nn, 1>;
    using VecM = Eigen::Matrix<double, Mm, 1>;
    using VecA = Eigen::Matrix<double, Nn == Eigen::Dynamic ? Eigen::Dynamic : Core::kAdaptive, 1>;
    const int N = N_, n = n_, m = m_, na = na_;
    const double* const y = p.y;
    double* const xi_out = p.xi;
    double* const u_out = p.u;
    double* const xdot_out = p.xdot;
    double* const zdot_out = p.zdot;
    double* const copy = p.copy;
    double* const metrics = p.metrics;
    const int* const vx = vx_.data();
    const int* const px = px_.data();
    const double* const X = y + n;
    const double* const Z = y + n * (N + 1);
    const double* const d = d_.data();
    const Eigen::Map<const VecN> x0(y, n);
    if (copy) std::copy(y, y + n, copy);
    const Pairs a_pairs{a_var_.data(), static_cast<int>(a_var_.size())};
    const Pairs b_pairs{b_var_.data(), static_cast<int>(b_var_.size())};
    const int avar = 2 * a_pairs.count, bvar = 2 * b_pairs.count;
    const int core_slots = core_.Slots();
    const double* r = rec_.data();
    // Fixed sizes: copies on the stack, which the compiler knows no store through p's pointers
    // touches; dynamic sizes: the members (no allocation).
    constexpr bool kDyn = Nn == Eigen::Dynamic;
    std::conditional_t<kDyn, decltype(a_)&, decltype(a_)> a = a_;
    std::conditional_t<kDyn, decltype(b_)&, decltype(b_)> b = b_;
    std::conditional_t<kDyn, decltype(h_)&, decltype(h_)> h = h_;  // eta_i
    [[maybe_unused]] alignas(16) lanes::Lane al[kLanes ? 16 : 1], bl[kLanes ? 8 : 1];  // A, B of a pair
    if constexpr (kLanes) {
      for (int e = 0; e < 16; ++e) al[e] = lanes::Set1(a_.data()[e]);
      for (int e = 0; e < 8; ++e) bl[e] = lanes::Set1(b_.data()[e]);
    }
    int done = 0;  // xi_j is computed for j < done
    bool finite = true, metrics_finite = true;
    [[maybe_unused]] lanes::Lane nonfinite = _mm_setzero_pd();  // the pairs' (AccumulateNonFinite)
    const int pad = core_slots & 1;
    for (int k = 0; k < N; ++k) {
      const int degree = static_cast<int>(r[0]), mode = static_cast<int>(r[1]), need = static_cast<int>(r[3]);
      const double g = r[2];
      for (; done <= need; ++done)
        Eigen::Map<VecN>(xi_out + done * n, n) =
            Eigen::Map<const VecN>(X + done * n, n) - x0 - Eigen::Map<const VecN>(d + done * n, n);
      if constexpr (kLanes) {
        if (mode == kPair) {
          const PairPass pp{y, X, Z, xi_out, u_out, xdot_out, zdot_out, copy, metrics, vx, px, N};
          r = Pair(pp, k, r, avar, bvar, core_slots, a_pairs, b_pairs, al, bl, nonfinite, metrics_finite);
          ++k;
          continue;
        }
      }
      const double* v = r + kHeader;
      const double* law = v + avar + bvar;
      const double* nb = law + core_slots;
      r = nb + 2 * degree + pad;
      Eigen::Map<VecN> xdot(xdot_out + k * n, n);
      double* u = u_out + k * m;
      double* zdot = zdot_out + k * na;
      if (copy) {  // fixed sizes: no call to memmove per robot
        Eigen::Map<VecN>(copy + n * (k + 1), n) = Eigen::Map<const VecN>(X + k * n, n);
        Eigen::Map<VecA>(copy + n * (N + 1) + k * na, na) = Eigen::Map<const VecA>(Z + k * na, na);
      }
      if (mode != kActive) {
        Eigen::Map<VecM>(u, m).setZero();
        Eigen::Map<VecA>(zdot, na).setZero();
        if (metrics) metrics_finite &= Metrics(y, X + k * n, xi_out + k * n, u, m, vx[k], px[k], metrics + kPassMetrics * k);
        if (mode == kStopped) {
          xdot.setZero();
          continue;
        }
      }
      CopyPairs(v, a_pairs, a.data(), n * n);
      CopyPairs(v + avar, b_pairs, b.data(), n * m);
      const Eigen::Map<const VecN> x(X + k * n, n), xi(xi_out + k * n, n);
      if (mode == kActive) {
        // eta_i = g_i xi_i + sum_j a_ij (xi_i - xi_j), summed in the graph's order.
        h = g * xi;
        for (int e = 0; e < degree; ++e)
          h += nb[2 * e] * (xi - Eigen::Map<const VecN>(xi_out + static_cast<int>(nb[2 * e + 1]) * n, n));
        auto each = [&](auto&& f) {
          for (int e = 0; e < degree; ++e)
            f(Eigen::Map<const VecN>(xi_out + static_cast<int>(nb[2 * e + 1]) * n, n), nb[2 * e]);
        };
        core_.Evaluate(law, g, b, x, xi, Eigen::Map<const VecN>(h.data(), n), Z + k * na, u, zdot, each);
        PositiveZeros(u, m);
        if (metrics) metrics_finite &= Metrics(y, X + k * n, xi_out + k * n, u, m, vx[k], px[k], metrics + kPassMetrics * k);
        finite = finite && Eigen::Map<const VecA>(zdot, na).allFinite();
      }
      xdot.noalias() = a * x;
      xdot.noalias() += b * Eigen::Map<const VecM>(u, m);
      finite = finite && xdot.allFinite();
    }
    if constexpr (kLanes) finite = finite && lanes::AllFinite(nonfinite);
    return finite && metrics_finite;
  }
  int PairedRobots() const override { return paired_; }

 private:
  static constexpr int kHeader = 4;
  static constexpr int kActive = 0, kCoasting = 1, kStopped = 2, kPair = 3;
  static constexpr bool kLanes = Nn == 4 && Mm == 2 && PairCore<Core>;

  // Entries of a matrix go in pairs (column-major positions 2p, 2p + 1): copied with one 16-byte
  // store, which the products' 16-byte loads can read straight from the store buffer (two 8-byte
  // stores would stall them).
  struct Pairs {
    const int* at;
    int count;
  };

  // What a pair reads and writes (Sweep's locals).
  struct PairPass {
    const double *y, *X, *Z;
    double *xi, *u, *xdot, *zdot, *copy, *metrics;
    const int *vx, *px;
    int N;
  };

  // Robot k's metric integrands (NetworkPass::metrics) in PlatoonSystem::QuadratureRhs' order;
  // false when one is not finite (|e| is finite when e^2 is; the squares are >= 0 or NaN).
  static bool Metrics(const double* x0, const double* x, const double* xi, const double* u, int m, int vx, int px,
                      double* q) {
    const double ev = x[vx] - x0[vx], ep = xi[px];
    double uu = 0.0;
    for (int k = 0; k < m; ++k) uu += u[k] * u[k];
    q[0] = ev * ev;
    q[1] = std::abs(ev);
    q[2] = ep * ep;
    q[3] = std::abs(ep);
    q[4] = uu;
    constexpr double kMax = std::numeric_limits<double>::max();
    return (q[0] <= kMax) & (q[2] <= kMax) & (uu <= kMax);
  }

  // eta_i, robot-major, in the one-robot path's expression.
  static void Eta(const double* xi_all, int i, double g, const double* nb, int degree, double* out) {
    using Vec4 = Eigen::Matrix<double, 4, 1>;
    Eigen::Map<Vec4> h(out);
    const Eigen::Map<const Vec4> xi(xi_all + 4 * i);
    h = g * xi;
    for (int e = 0; e < degree; ++e) h += nb[2 * e] * (xi - Eigen::Map<const Vec4>(xi_all + static_cast<int>(nb[2 * e + 1]) * 4));
  }

  // Robots k and k + 1 from their pair record at r, one per lane; returns the next record.
  __attribute__((always_inline)) const double* Pair(const PairPass& p, int k, const double* r, int avar, int bvar,
                                                    int core_slots, Pairs a_pairs, Pairs b_pairs, lanes::Lane* al,
                                                    lanes::Lane* bl, lanes::Lane& nonfinite, bool& metrics_finite) {
    using lanes::Lane;
    constexpr int na = Core::kAdaptive;
    const int deg_a = static_cast<int>(r[0]), deg_b = static_cast<int>(r[2]);
    const double* body = r + kHeader;  // lane s at body + 2 s
    const double* nb_a = body + 2 * (1 + avar + bvar + core_slots);
    const double* nb_b = nb_a + 2 * deg_a;
    const int ia = k, ib = k + 1;
    alignas(16) double ha[4], hb[4];
    Eta(p.xi, ia, body[0], nb_a, deg_a, ha);
    Eta(p.xi, ib, body[1], nb_b, deg_b, hb);
    if (p.copy) {
      Eigen::Map<Eigen::Matrix<double, 8, 1>>(p.copy + 4 * (k + 1)) = Eigen::Map<const Eigen::Matrix<double, 8, 1>>(p.X + 4 * k);
      if constexpr (na > 0)
        Eigen::Map<Eigen::Matrix<double, 2 * na, 1>>(p.copy + 4 * (p.N + 1) + k * na) =
            Eigen::Map<const Eigen::Matrix<double, 2 * na, 1>>(p.Z + k * na);
    }
    Lane x[4], xi[4], eta[4], z[2], u[2], zd[2];
    lanes::Gather4(p.X + 4 * ia, p.X + 4 * ib, x);
    lanes::Gather4(p.xi + 4 * ia, p.xi + 4 * ib, xi);
    lanes::Gather4(ha, hb, eta);
    if constexpr (na == 2) lanes::Transpose(_mm_loadu_pd(p.Z + 2 * ia), _mm_loadu_pd(p.Z + 2 * ib), z[0], z[1]);
    if constexpr (na == 1) z[0] = _mm_loadu_pd(p.Z + ia);
    for (int s = 0; s < a_pairs.count; ++s) {
      al[2 * a_pairs.at[s]] = lanes::Load(body + 2 * (1 + 2 * s));
      al[2 * a_pairs.at[s] + 1] = lanes::Load(body + 2 * (2 + 2 * s));
    }
    for (int s = 0; s < b_pairs.count; ++s) {
      bl[2 * b_pairs.at[s]] = lanes::Load(body + 2 * (1 + avar + 2 * s));
      bl[2 * b_pairs.at[s] + 1] = lanes::Load(body + 2 * (2 + avar + 2 * s));
    }
    core_.EvaluatePair(body + 2 * (1 + avar + bvar), bl, x, xi, eta, z, u, zd);
    u[0] = u[0] + lanes::Set1(0.0);  // PositiveZeros
    u[1] = u[1] + lanes::Set1(0.0);
    for (int e = 0; e < na; ++e) nonfinite = lanes::AccumulateNonFinite(nonfinite, zd[e]);
    Lane xd[4], bu[4];
    lanes::MatVec<4, 4>(al, x, xd);
    lanes::MatVec<4, 2>(bl, u, bu);
    for (int e = 0; e < 4; ++e) {
      xd[e] = xd[e] + bu[e];
      nonfinite = lanes::AccumulateNonFinite(nonfinite, xd[e]);
    }
    lanes::Scatter4(xd, p.xdot + 4 * ia, p.xdot + 4 * ib);
    Lane ua, ub;
    lanes::Transpose(u[0], u[1], ua, ub);
    _mm_storeu_pd(p.u + 2 * ia, ua);
    _mm_storeu_pd(p.u + 2 * ib, ub);
    if constexpr (na == 2) {
      lanes::Transpose(zd[0], zd[1], ua, ub);
      _mm_storeu_pd(p.zdot + 2 * ia, ua);
      _mm_storeu_pd(p.zdot + 2 * ib, ub);
    }
    if constexpr (na == 1) _mm_storeu_pd(p.zdot + ia, zd[0]);
    if (p.metrics)
      for (const int i : {ia, ib})
        metrics_finite &= Metrics(p.y, p.X + 4 * i, p.xi + 4 * i, p.u + 2 * i, 2, p.vx[i], p.px[i], p.metrics + kPassMetrics * i);
    return nb_b + 2 * deg_b;
  }

  static void CopyPairs(const double* from, Pairs pairs, double* to, int size) {
    for (int s = 0; s < pairs.count; ++s) {
      const int at = 2 * pairs.at[s];
      if (at + 1 < size) {
        std::memcpy(to + at, from + 2 * s, 2 * sizeof(double));
      } else {
        to[at] = from[2 * s];
      }
    }
  }
  // The pairs of entries of M (per robot, by get) that are not the same, bit for bit, in every
  // robot; the first robot's M holds the others.
  template <class Get>
  static std::vector<int> VaryingPairs(const NetworkStructure& net, Get&& get) {
    const Eigen::MatrixXd& first = get(*net.agents[0]);
    std::vector<int> pairs;
    for (int p = 0; 2 * p < first.size(); ++p) {
      bool same = true;
      for (const Agent* a : net.agents)
        for (int c = 2 * p; c < std::min<int>(2 * p + 2, first.size()); ++c)
          same = same && kernel_detail::SameBits(get(*a).data()[c], first.data()[c]);
      if (!same) pairs.push_back(p);
    }
    return pairs;
  }
  static void PushPairs(const Eigen::MatrixXd& M, const std::vector<int>& pairs, std::vector<double>& out) {
    for (int p : pairs) out.insert(out.end(), {M.data()[2 * p], 2 * p + 1 < M.size() ? M.data()[2 * p + 1] : 0.0});
  }

  void Build(const NetworkStructure& net) {
    a_ = net.agents[0]->A;
    b_ = net.agents[0]->B;
    a_var_ = VaryingPairs(net, [](const Agent& a) -> const Eigen::MatrixXd& { return a.A; });
    b_var_ = VaryingPairs(net, [](const Agent& a) -> const Eigen::MatrixXd& { return a.B; });
    std::vector<char> active(N_, 0);
    for (int i : net.active) active[i - 1] = 1;
    d_.resize(static_cast<std::size_t>(N_) * n_);
    for (const Agent* a : net.agents) {
      vx_.push_back(a->vx_index);
      px_.push_back(a->px_index);
    }
    for (int i = 1; i <= N_; ++i)
      std::copy(net.agents[i - 1]->offset.data(), net.agents[i - 1]->offset.data() + n_, d_.data() + (i - 1) * n_);
    const auto mode = [&](int i) {
      return !net.stopped.empty() && net.stopped[i - 1] ? kStopped : active[i - 1] ? kActive : kCoasting;
    };
    const auto need = [&](int i) {
      int last = i - 1;
      for (int e = net.in_ptr[i - 1]; e < net.in_ptr[i]; ++e) last = std::max(last, net.in_j[e]);
      return last;
    };
    const auto degree = [&](int i) { return static_cast<double>(net.in_ptr[i] - net.in_ptr[i - 1]); };
    const auto neighbours = [&](int i) {
      for (int e = net.in_ptr[i - 1]; e < net.in_ptr[i]; ++e) rec_.insert(rec_.end(), {net.in_w[e], static_cast<double>(net.in_j[e])});
    };
    for (int i = 1; i <= N_; ++i) {
      if (pairs_ && i < N_ && mode(i) == kActive && mode(i + 1) == kActive) {
        rec_.insert(rec_.end(), {degree(i), static_cast<double>(kPair), degree(i + 1),
                                 static_cast<double>(std::max(need(i), need(i + 1)))});
        const std::vector<double> a = Body(net, i, true), b = Body(net, i + 1, true);
        for (std::size_t s = 0; s < a.size(); ++s) rec_.insert(rec_.end(), {a[s], b[s]});
        neighbours(i);
        neighbours(i + 1);
        paired_ += 2;
        ++i;
        continue;
      }
      rec_.insert(rec_.end(), {degree(i), static_cast<double>(mode(i)), net.g[i - 1], static_cast<double>(need(i))});
      const std::vector<double> body = Body(net, i, mode(i) == kActive);
      rec_.insert(rec_.end(), body.begin() + 1, body.end());
      neighbours(i);
      if (core_.Slots() % 2) rec_.push_back(0.0);  // records stay 16-byte aligned
    }
  }
  // Robot i's [g_i, varying entries of A_i and B_i, the core's record (zeros unless active)].
  std::vector<double> Body(const NetworkStructure& net, int i, bool active) const {
    const Agent& a = *net.agents[i - 1];
    std::vector<double> out{net.g[i - 1]};
    PushPairs(a.A, a_var_, out);
    PushPairs(a.B, b_var_, out);
    const std::size_t at = out.size();
    out.resize(at + core_.Slots(), 0.0);
    if (active) core_.Pack(i, out.data() + at);
    return out;
  }

  int N_, n_, m_, na_;
  Core core_;
  std::vector<double> rec_, d_;
  std::vector<int> a_var_, b_var_;  // pairs of entries that differ between robots (CopyPairs)
  std::vector<int> vx_, px_;        // the agents' v_x and p_x within x (Metrics)
  Eigen::Matrix<double, Nn, Nn> a_;
  Eigen::Matrix<double, Nn, Mm> b_;  // A and B of the first robot (the entries all share)
  Eigen::Matrix<double, Nn, 1> h_;   // eta_i (dynamic sizes)
  bool pairs_ = false;               // two robots per record where both are active (kLanes)
  int paired_ = 0;                   // robots in pair records
};

// The kernel of a law whose core is Core<Nn, Mm>: fixed sizes for the 4-state agents (n = 4,
// m = 2), dynamic ones otherwise.
template <template <int, int> class Core, class... Args>
std::unique_ptr<LawKernel> MakeFusedKernel(const NetworkStructure& net, const Args&... args) {
  if (net.n == 4 && net.m == 2) return std::make_unique<FusedKernel<4, 2, Core<4, 2>>>(net, Core<4, 2>(net, args...));
  using Dyn = Core<Eigen::Dynamic, Eigen::Dynamic>;
  return std::make_unique<FusedKernel<Eigen::Dynamic, Eigen::Dynamic, Dyn>>(net, Dyn(net, args...));
}

}  // namespace concord
