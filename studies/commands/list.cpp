// concord --list: every registered plug-in, one line each, read from the registries themselves.
#include <ostream>

#include <fmt/format.h>

#include "lib/laws/registry.h"
#include "lib/model/topologies.h"
#include "lib/scenario/schema.h"
#include "solvers/nlp/solver.h"
#include "solvers/ode/backend.h"
#include "studies/commands/commands.h"
#include "studies/verify/checks/check.h"
#include "synthesis/backends/backend.h"

namespace concord {

namespace {

void Line(std::ostream& out, const std::string& name, const std::string& text) {
  out << fmt::format("  {:<24} {}\n", name, text);
}

// "law.r = 5, law.phi = 1, ...": the law's own keys with their defaults.
std::string LawOptionsText(const LawPlugin& law) {
  KeyListArchive keys;
  law.defaults->Clone()->Serialize(keys);
  std::string text;
  for (const auto& k : keys.keys()) text += (text.empty() ? "law." : ", law.") + k.name + " = " + k.value;
  return text.empty() ? "no options of its own" : text;
}

std::string CapabilitiesText(const ode::IntegratorCapabilities& c) {
  std::vector<std::string> v;
  v.push_back(c.fixed_step ? "fixed step" : "adaptive");
  if (c.implicit) v.push_back("implicit");
  if (c.analytic_jacobian) v.push_back("analytic Jacobian");
  if (!c.linear_solvers.empty()) v.push_back("linear_solver " + JoinNames(c.linear_solvers, "|"));
  if (c.native_state_events) v.push_back("its own state-event location");
  if (!c.dense_output.empty()) v.push_back("dense output: " + c.dense_output);
  return JoinNames(v);
}

void ListLaws(std::ostream& out) {
  out << "laws (law.name; every law's options are law.* keys):\n";
  for (const auto& law : Laws().Entries()) {
    Line(out, law.name, law.summary);
    Line(out, "", LawOptionsText(law));
  }
}

void ListIntegrators(std::ostream& out) {
  out << "integrators (integrator.name):\n";
  for (const auto& e : ode::Integrators().Entries())
    Line(out, e.name, e.summary + " [" + CapabilitiesText(e.capabilities) + "]");
}

void ListSynthBackends(std::ostream& out) {
  out << "synthesis backends (synth --backend; nlopt/ALGORITHM is --backend nlopt --algorithm ALGORITHM):\n";
  for (const auto& b : synthesis::SynthBackends().Entries()) {
    std::string note = b.refusal.empty() ? b.scope : "";  // a refused backend's summary says why
    if (b.unavailable && !b.unavailable().empty()) note += " (not in this build: " + b.unavailable() + ")";
    Line(out, b.name, b.summary + note);
  }
}

void ListNlpSolvers(std::ostream& out) {
  out << "NLP solvers (beneath the synthesis backends):\n";
  for (const auto& s : nlp::Solvers().Entries()) Line(out, s.name, s.summary);
}

void ListTopologies(std::ostream& out) {
  out << "topologies (topology: NAME, {generator: NAME, k, seed, weights}, or inline {pinning, edges}):\n";
  for (const auto& t : Topologies().Entries()) {
    std::string note;
    if (t.seeded) note = fmt::format(" ({0} or {0}:SEED)", t.name);
    if (t.generate) note += t.takes_k ? " (generator, with k)" : " (generator)";
    if (t.followers > 0) note += fmt::format(" ({} followers)", t.followers);
    Line(out, t.name, t.summary + note);
  }
}

void ListChecks(std::ostream& out) {
  out << "verify checks (report.json conditions[].id):\n";
  for (const auto& c : VerifyChecks().Entries())
    Line(out, c.name, fmt::format("{}, per {}: {}", ToString(c.phase), ToString(c.scope), c.summary));
}

}  // namespace

int RunList(std::ostream& out) {
  ListLaws(out);
  ListIntegrators(out);
  ListSynthBackends(out);
  ListNlpSolvers(out);
  ListTopologies(out);
  ListChecks(out);
  return 0;
}

}  // namespace concord
