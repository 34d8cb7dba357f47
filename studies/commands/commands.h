// One Run function per subcommand; the CLI only fills these structs. Each returns the exit code
// (DESIGN.md: 0 done, 1 ran but could not give what was asked); InputError means exit 2.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace concord {

struct SimulateOptions {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;  // KEY=VALUE, applied in order (--law etc. become sets)
  std::string gains;              // replaces the scenario's gains file
  bool force = false;
  bool plots = true;
  bool quiet = false;
  std::string max_memory;  // --max-memory: "" half the available memory, SIZE, or none
  std::string max_disk;    // --max-disk: "" the free space of --out's filesystem, SIZE, or none
};
int RunSimulate(const SimulateOptions& o);

struct ReproduceOptions {
  std::string what = "all";  // table2 | table3 | figures | all
  std::string scenario;         // default: data/paper/scenario.yaml
  std::string out;
  std::vector<std::string> sets;
  bool force = false;
  bool plots = true;
  std::string max_memory;  // --max-memory: "" half the available memory, SIZE, or none
  std::string max_disk;    // --max-disk: "" the free space of --out's filesystem, SIZE, or none
};
int RunReproduce(const ReproduceOptions& o);

struct SynthCommandOptions {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  std::string form = "proof";
  std::string objective = "feasible";
  double qmin = 1.0;
  double epsilon = 1e-6;
  bool normalise = false;
  std::string backend = "ipopt";  // ipopt | nlopt | care | all
  std::string algorithm = "slsqp";
  std::string gain_convention = "paper";
  std::vector<int> robots;  // empty: all
  bool force = false;
  int jobs = 1;  // threads for the per-robot solves (outputs do not depend on it)
  std::string max_memory;  // --max-memory: "" half the available memory, SIZE, or none
  std::string export_sdpa;  // --export-sdpa DIR: each robot's SDP as a .dat-s file; empty: none
};
int RunSynth(const SynthCommandOptions& o);

struct VerifyOptions {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  std::string gains;
  bool strict = false;  // exit 1 when a condition fails
  bool force = false;
  std::string max_memory;  // --max-memory: "" half the available memory, SIZE, or none
  std::string max_disk;    // --max-disk: "" the free space of --out's filesystem, SIZE, or none
};
int RunVerify(const VerifyOptions& o);

struct SweepOptions {
  std::string spec;   // the sweep spec (YAML)
  std::string out;
  int jobs = 1;       // points in parallel threads (per MPI rank)
  bool resume = false;  // continue the interrupted sweep of DIR (its journal beside DIR)
  bool force = false;   // replace DIR; discard an interrupted sweep's journal (without --resume)
  bool plots = true;    // heat maps (SVG through gnuplot)
  bool quiet = false;   // no progress
  std::string max_memory;  // --max-memory: "" half the available memory, SIZE, or none
  std::string max_disk;    // --max-disk: "" the free space of --out's filesystem, SIZE, or none
};
int RunSweep(const SweepOptions& o);

std::string VersionText();

// Every registered law (with its options), integrator, synthesis backend, NLP solver, topology
// and verify check, one line each (concord --list).
int RunList(std::ostream& out);

}  // namespace concord
