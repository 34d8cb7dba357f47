// gains: {family: {file, draw, seed, masses, perturb}} (docs/generated.md). Read, checked and
// drawn with the scenario (its robots are read before its gains); completed once law.gains_from
// is known (FamilyGains, from ParseInPlace).
#include "lib/scenario/gains_family.h"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "lib/model/generators.h"
#include "lib/scenario/scenario.h"
#include "lib/scenario/sections.h"
#include "lib/scenario/limits.h"
#include "solvers/common/errors.h"

namespace concord {

namespace {

// Streams of their own, so that a family seed equal to agents.seed does not tie a robot's design
// to its drawn mass (both would read SeededUniform(seed, i, 0)).
constexpr std::uint64_t kDrawStream = 0x46414d494c593a44ull;     // "FAMILY:D"
constexpr std::uint64_t kPerturbStream = 0x46414d494c593a50ull;  // "FAMILY:P"

std::string DesignName(const GainsFamily& f, int k) {
  return fmt::format("design {} (robots.{} of {})", k + 1, f.design_ids[k], f.file);
}

// A design's matrices against the robot that drew it (the first such robot is named).
void CheckDesignSize(Archive& a, const GainsFamily& f, int k, int robot, const Agent& agent) {
  const AgentGains& d = f.designs.robots.at(f.design_ids[k]);
  const int n = agent.n(), m = agent.m();
  auto check = [&](const Eigen::MatrixXd& M, const char* name, int rows, int cols) {
    if (M.size() && (M.rows() != rows || M.cols() != cols))
      a.Fail("file", fmt::format("{} has a {}x{} {}; robot {}, which draws it, has {} states and {} inputs "
                                 "(expected {}x{})",
                                 DesignName(f, k), M.rows(), M.cols(), name, robot, n, m, rows, cols));
  };
  check(d.P, "P", n, n);
  check(d.K_file, "K", m, n);
  check(d.Gamma_file, "Gamma", n, n);
  check(d.Q, "Q", n, n);
}

// The family file, relative to the scenario's folder; its designs read and counted.
void ReadDesigns(Archive& a, const Scenario& s, GainsFamily& f) {
  namespace fs = std::filesystem;
  if (!a.Has("file")) a.Fail("file", "required: a gains file whose robots entries are the family's designs");
  std::string file;
  a.Text("file", file);
  if (file.empty()) a.Fail("file", "expected a gains file (concord.gains/1), found an empty name");
  const fs::path base = s.file.empty() ? fs::current_path() : fs::path(s.file).parent_path();
  const fs::path p = fs::path(file).is_absolute() ? fs::path(file) : base / file;
  f.file = fs::absolute(p).lexically_normal().string();
  if (!fs::exists(f.file))
    a.Fail("file", "no such file: " + f.file + " (relative paths are relative to the scenario file)");
  if (IsSpecialFile(f.file)) a.Fail("file", f.file + " " + kSpecialFile);
  f.designs = LoadGains(f.file);
  f.design_ids.clear();
  for (const auto& [id, g] : f.designs.robots) f.design_ids.push_back(id);
  if (f.design_ids.empty()) a.Fail("file", f.file + " has no designs: expected at least one robots entry {P, ...}");
}

void SerializeMasses(Archive& a, GainsFamily& f) {
  const int M = static_cast<int>(f.design_ids.size());
  if (a.reading() && !a.Has("masses")) {
    if (f.draw == FamilyDraw::kByMass)
      a.Fail("masses", fmt::format("required with draw: by-mass: one mass per design ({} designs)", M));
    return;
  }
  if (!a.reading() && f.masses.empty()) return;
  Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(f.masses.data(), static_cast<int>(f.masses.size()));
  a.Vector("masses", v, -1);
  if (!a.reading()) return;
  if (v.size() != M)
    a.Fail("masses", fmt::format("expected one mass per design: {} (the robots entries of {}), found {}", M, f.file,
                                 v.size()));
  for (int k = 0; k < M; ++k)
    if (!(v(k) > 0) || !std::isfinite(v(k)))
      a.Fail("masses", fmt::format("expected positive finite masses, found {} for {}", NumberText(v(k)), DesignName(f, k)));
  f.masses.assign(v.data(), v.data() + M);
}

void SerializePerturb(Archive& a, GainsFamily& f) {
  if (a.reading() ? !a.Has("perturb") : !f.perturb_relative) return;
  a.Section(
      "perturb",
      [&](Archive& p) {
        if (p.reading() && !p.Has("relative"))
          p.Fail("relative", "required: the relative size eps of the perturbation of K, 0..1");
        double eps = f.perturb_relative.value_or(0.0);
        p.Number("relative", eps, [](double v) {
          return v >= 0 && v <= 1 ? std::string() : "expected a relative perturbation 0..1";
        });
        f.perturb_relative = eps;
        p.Unsigned("seed", f.perturb_seed);
      },
      Style::kFlow);
}

// Every robot's design, and each design checked against the robots that draw it.
void Draw(Archive& a, const Scenario& s, GainsFamily& f) {
  const int M = static_cast<int>(f.design_ids.size());
  f.drawn.assign(s.robots.size(), 0);
  std::vector<bool> checked(M, false);
  for (const auto& [id, agent] : s.robots) {
    if (f.draw == FamilyDraw::kByMass && !(agent.mass > 0))
      a.Fail("draw", fmt::format("by-mass needs every robot's mass; robot {} was given by its A and B", id));
    const int k = DrawDesign(f.draw, id, M, f.seed, agent.mass, f.masses);
    f.drawn[id - 1] = k;
    if (!checked[k]) CheckDesignSize(a, f, k, id, agent);
    checked[k] = true;
  }
}

}  // namespace

const char* ToString(FamilyDraw d) {
  switch (d) {
    case FamilyDraw::kCycle: return "cycle";
    case FamilyDraw::kByMass: return "by-mass";
    default: return "seeded";
  }
}

int DrawDesign(FamilyDraw draw, int robot, int designs, std::uint64_t seed, double mass,
               const std::vector<double>& masses) {
  CONCORD_THROW_UNLESS(designs >= 1 && robot >= 1, "a family of at least one design, robots from 1");
  switch (draw) {
    case FamilyDraw::kCycle: return (robot - 1) % designs;
    case FamilyDraw::kByMass: {
      CONCORD_THROW_UNLESS(static_cast<int>(masses.size()) == designs && mass > 0, "by-mass: one mass per design");
      int best = 0;
      double best_d = INFINITY;
      for (int k = 0; k < designs; ++k) {
        const double d = std::abs(std::log(mass) - std::log(masses[k]));
        if (d < best_d) best_d = d, best = k;  // strict: the lower design on a tie
      }
      return best;
    }
    default: {
      const double u = SeededUniform(seed ^ kDrawStream, static_cast<std::uint64_t>(robot), 0);
      return std::min(designs - 1, static_cast<int>(std::floor(u * designs)));
    }
  }
}

Eigen::MatrixXd PerturbGain(const Eigen::MatrixXd& K, double relative, std::uint64_t seed, int robot) {
  Eigen::MatrixXd out = K;
  for (int r = 0; r < K.rows(); ++r)
    for (int c = 0; c < K.cols(); ++c) {
      const std::uint64_t entry = 1 + static_cast<std::uint64_t>(r) * K.cols() + c;
      const double u = SeededUniform(seed ^ kPerturbStream, static_cast<std::uint64_t>(robot), entry);
      out(r, c) = K(r, c) * (1.0 + relative * (2.0 * u - 1.0));
    }
  return out;
}

void SerializeGainsFamily(Archive& a, Scenario& s) {
  GainsFamily& f = *s.gains_family;
  if (a.reading()) {
    f.where = a.Where("file");
    ReadDesigns(a, s, f);
  } else {
    a.Text("file", f.file);
  }
  a.Enum("draw", f.draw, {{FamilyDraw::kSeeded, "seeded"}, {FamilyDraw::kCycle, "cycle"}, {FamilyDraw::kByMass, "by-mass"}});
  a.Unsigned("seed", f.seed);
  SerializeMasses(a, f);
  SerializePerturb(a, f);
  if (a.reading()) Draw(a, s, f);
}

GainSet FamilyGains(const Scenario& s) {
  const GainsFamily& f = *s.gains_family;
  GainSet g;
  g.source = f.file;
  g.convention = f.designs.convention;
  for (const auto& [id, agent] : s.robots) {
    const int k = f.drawn.at(id - 1);
    const AgentGains& d = f.designs.robots.at(f.design_ids[k]);
    if (s.law.gains_from == "file" && (d.K_file.size() == 0 || d.Gamma_file.size() == 0))
      throw InputError(f.where, "gains.family.file",
                       fmt::format("law.gains_from: file takes K and Gamma from the designs; {} has no {}",
                                   DesignName(f, k), d.K_file.size() == 0 ? "K" : "Gamma"));
    AgentGains& out = g.robots[id];
    out.P = d.P;
    out.K_file = d.K_file;
    out.Gamma_file = d.Gamma_file;
    out.Q = d.Q;
  }
  CompleteGains(g, s.robots, s.law.gains_from);
  for (auto& [id, out] : g.robots) {
    if (f.perturb_relative) out.K = PerturbGain(out.K, *f.perturb_relative, f.perturb_seed, id);
    out.K_file = out.K;
    out.Gamma_file = out.Gamma;
  }
  return g;
}

}  // namespace concord
