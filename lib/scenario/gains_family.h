// gains: {family: {...}} (docs/generated.md, "Gains drawn from a family"): each robot's P_i
// (and K_i, Gamma_i) taken from a library of designs — the robots entries of a gains file — by a
// seeded draw, cyclically, or by the nearest design mass; optionally with K_i perturbed around
// the drawn design. Every draw is a pure function of (seed, robot): robot i's design does not
// depend on the number of robots.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lib/model/gains.h"

namespace concord {

struct Scenario;

enum class FamilyDraw { kSeeded, kCycle, kByMass };  // seeded | cycle | by-mass
const char* ToString(FamilyDraw d);

struct GainsFamily {
  std::string file;  // absolute; its robots entries, in increasing id, are designs 1..M
  FamilyDraw draw = FamilyDraw::kSeeded;
  std::uint64_t seed = 1;       // seeded: the draw's seed
  std::vector<double> masses;   // by-mass: design k's mass, one per design (> 0)
  std::optional<double> perturb_relative;  // perturb.relative: each K entry times 1 + eps (2u - 1)
  std::uint64_t perturb_seed = 1;
  // Read from file and drawn when the scenario is read (not written back):
  GainSet designs;
  std::vector<int> design_ids;  // the file's robot ids, increasing: design k is design_ids[k - 1]
  std::vector<int> drawn;       // robot i (1..N) takes design drawn[i - 1] (0-based)
  std::string where;            // file:line:column of the file key (the section when absent)
};

// The design (0-based, of `designs`) robot `robot` takes. mass: the robot's (by-mass); masses: the
// designs' (by-mass). seeded: floor(M u), u = SeededUniform on the seed's own stream; cycle:
// (robot - 1) mod M; by-mass: the nearest |ln mass - ln masses[k]|, the lower k on a tie.
int DrawDesign(FamilyDraw draw, int robot, int designs, std::uint64_t seed, double mass,
               const std::vector<double>& masses);

// K with entry (r, c) scaled by 1 + relative (2u - 1), u = SeededUniform(seed's own stream,
// robot, 1 + r cols + c): zeros stay zero (the decoupled channels stay decoupled).
Eigen::MatrixXd PerturbGain(const Eigen::MatrixXd& K, double relative, std::uint64_t seed, int robot);

// The scenario's gains from its family, completed under law.gains_from (K, Gamma from the drawn
// P and the robot's own B, or the design's K and Gamma), then K perturbed. K_file and Gamma_file
// are set to the K and Gamma simulated, so that gains.yaml and verify see what runs.
// InputError at the family's file key (law.gains_from: file with a design lacking K or Gamma).
GainSet FamilyGains(const Scenario& s);

}  // namespace concord
