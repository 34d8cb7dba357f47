// concord sweep: every point of a spec, in threads and over MPI ranks, journalled so that a killed
// sweep resumes; results ordered by point index whatever the order of completion.
//
// The journal lives in DIR's in-progress folder, PARENT/.NAME.sweep-partial/journal.jsonl (a fixed
// name beside DIR, so a later --resume finds it whatever the process id). Its first line names the
// sweep (a fingerprint of the points, the columns and the base scenario); each further line is one
// finished point, written by one write(2) on an O_APPEND descriptor and fdatasync'ed. A kill loses
// at most the points in flight and perhaps a torn last line, which resume ignores. The outputs are
// then written through OutputDir (temporary folder renamed into place) and the journal folder is
// removed.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "solvers/common/errors.h"
#include "lib/scenario/scenario.h"
#include "lib/scenario/yaml_reader.h"
#include "studies/sweep/cluster.h"
#include "studies/commands/commands.h"
#include "studies/common/common.h"
#include "studies/common/output_dir.h"
#include "studies/report/plots.h"
#include "studies/common/progress.h"
#include "studies/sweep/point.h"
#include "studies/sweep/report.h"
#include "studies/sweep/spec.h"

namespace concord {

namespace fs = std::filesystem;

namespace {

constexpr const char* kJournalSchema = "concord.sweep-journal/1";

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint64_t Fnv1a(const std::string& text, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// What identifies a sweep's results: its points, columns, policies and the base's files.
std::string Fingerprint(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                        const std::vector<std::string>& columns, const std::string& gains_file) {
  std::string text = spec.gains + "|" + ExactNumber(spec.divergence_threshold) + "|" + ExactNumber(spec.analysis_dt) + "|" + spec.synthesis.form + "|" +
                     spec.synthesis.objective + "|" + ExactNumber(spec.synthesis.qmin) + "|" +
                     ExactNumber(spec.synthesis.epsilon) + "|" + spec.synthesis.backend + "|" +
                     spec.synthesis.gain_convention + (spec.synthesis.normalise ? "|n" : "|-");
  for (const auto& p : points) {
    text += '\n';
    text += std::to_string(p.index);
    for (const auto& s : p.sets) {
      text += '\t';
      text += s;
    }
  }
  for (const auto& c : columns) {
    text += ',';
    text += c;
  }
  text += Slurp(spec.base) + Slurp(gains_file);
  return fmt::format("{:016x}", Fnv1a(text));
}

std::string JournalLine(const SweepPointResult& r, int rank) {
  const nlohmann::json j = {{"index", r.index}, {"status", r.status}, {"cells", r.cells},
                            {"json", r.json},   {"wall_s", r.wall_s}, {"rank", rank}};
  return j.dump() + "\n";
}

// A journal line back into a result; empty for a torn or foreign line.
std::optional<std::pair<SweepPointResult, int>> ParseJournalLine(const std::string& line, std::size_t ncols,
                                                                  std::size_t npoints) {
  try {
    const auto j = nlohmann::json::parse(line);
    SweepPointResult r;
    r.index = j.at("index").get<int>();
    r.status = j.at("status").get<std::string>();
    r.cells = j.at("cells").get<std::vector<std::string>>();
    r.json = j.at("json").get<std::string>();
    r.wall_s = j.at("wall_s").get<double>();
    if (r.index < 0 || static_cast<std::size_t>(r.index) >= npoints || r.cells.size() != ncols) return std::nullopt;
    return std::make_pair(r, j.value("rank", 0));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

class Journal {
 public:
  Journal() = default;
  ~Journal() {
    if (fd_ >= 0) ::close(fd_);
  }
  void Open(const fs::path& file) {
    fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(fmt::format("cannot open {}: {}", file.string(), std::strerror(errno)));
  }
  void Close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  // One write(2) per line (O_APPEND), then fdatasync: a kill leaves whole lines and at most a
  // torn last one.
  void Append(const std::string& line) {
    std::size_t off = 0;
    while (off < line.size()) {
      const ssize_t w = ::write(fd_, line.data() + off, line.size() - off);
      if (w < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(fmt::format("writing the sweep journal: {}", std::strerror(errno)));
      }
      off += static_cast<std::size_t>(w);
    }
    ::fdatasync(fd_);
  }

 private:
  int fd_ = -1;
};

// Temporary output folders of killed runs (".NAME.tmp-PID" with no such process) are garbage.
void RemoveStaleTemporaries(const fs::path& parent, const std::string& name) {
  std::error_code ec;
  const std::string prefix = "." + name + ".tmp-";
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(prefix, 0) != 0) continue;
    const std::string pid = f.substr(prefix.size());
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (pid == std::to_string(getpid())) continue;
    if (::kill(std::stoi(pid), 0) == 0 || errno == EPERM) continue;  // still running
    fs::remove_all(e.path(), ec);
  }
}

}  // namespace

namespace {

int RunSweepOn(const Cluster& cluster, const SweepOptions& o);

}  // namespace

int RunSweep(const SweepOptions& o) {
  Cluster cluster;  // MPI_Init only under a launcher
  if (cluster.rank() == 0) return RunSweepOn(cluster, o);
  try {
    return RunSweepOn(cluster, o);
  } catch (const InputError&) {
    return 2;  // every rank reads the spec; rank 0 reports what is wrong with it
  }
}

namespace {

int RunSweepOn(const Cluster& cluster, const SweepOptions& o) {
  const bool root = cluster.rank() == 0;
  // Every rank reads and expands the spec the same way; a bad spec fails on every rank.
  const SweepSpec spec = LoadSweepSpec(o.spec);
  if (o.jobs < 1 || o.jobs > 1024) throw InputError(fmt::format("--jobs {}", o.jobs), "", "expected 1..1024 threads");
  const std::vector<SweepPoint> points = ExpandPoints(spec);
  if (points.empty()) throw InputError(o.spec, "axes", "the spec has no points");
  SweepContext ctx;
  ctx.spec = &spec;
  ctx.base_root = LoadYamlFile(spec.base);
  const Scenario base = ParseScenario(ctx.base_root, spec.base, spec.sets);
  ctx.followers = base.followers();
  const std::vector<std::string> columns = SweepColumns(spec, ctx.followers);
  for (std::size_t k = 0; k < spec.heatmaps.size(); ++k) {
    const auto& h = spec.heatmaps[k];
    for (const auto* c : {&h.value, &h.boundary}) {
      if (c->empty() || std::find(columns.begin(), columns.end(), *c) != columns.end()) continue;
      const std::string near = NearestName(*c, columns);
      throw InputError(o.spec, fmt::format("heatmaps[{}].{}", k + 1, c == &h.value ? "value" : "boundary"),
                       fmt::format("'{}' is not a results.csv column{}", *c, near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
  }
  const bool plots = o.plots && !spec.heatmaps.empty();
  if (plots && !GnuplotAvailable())
    throw InputError("sweep", "heatmaps", "gnuplot is not installed (scripts/setup.sh installs gnuplot-nox); "
                                          "remove the heat maps or pass --no-plots");

  // Rank 0 owns the folders: check DIR, find or start the journal. Its verdict reaches every rank.
  fs::path final_dir, partial;
  std::map<int, std::pair<SweepPointResult, int>> done;  // index -> (result, rank)
  Journal journal;
  std::vector<int> status = {0};
  const std::string fingerprint = Fingerprint(spec, points, columns, base.gains_file);
  if (root) {
    try {
      {
        OutputDir probe(o.out, o.force);  // the checks of every command; removed at once
        final_dir = probe.final_path();
      }
      partial = final_dir.parent_path() / ("." + final_dir.filename().string() + ".sweep-partial");
      const fs::path jfile = partial / "journal.jsonl";
      std::error_code ec;
      if (fs::exists(partial, ec) && !o.resume) {
        if (!o.force)
          throw InputError("--out " + o.out, "",
                           fmt::format("an interrupted sweep of this folder is in {}: pass --resume to continue it, "
                                       "or --force to start over", partial.string()));
        fs::remove_all(partial, ec);
      }
      bool fresh = true;
      if (o.resume && fs::exists(jfile, ec)) {
        std::ifstream in(jfile, std::ios::binary);
        std::string line;
        bool header = true;
        while (std::getline(in, line)) {
          if (in.eof()) break;  // no newline: a torn last line
          if (header) {
            header = false;
            nlohmann::json h;
            try {
              h = nlohmann::json::parse(line);
            } catch (const std::exception&) {
            }
            if (!h.is_object() || h.value("schema", "") != kJournalSchema || h.value("fingerprint", "") != fingerprint)
              throw InputError("--resume", "",
                               fmt::format("the interrupted sweep in {} is not of this spec (its points, columns or "
                                           "base scenario differ): pass --force without --resume to start over",
                                           partial.string()));
            fresh = false;
            continue;
          }
          if (auto r = ParseJournalLine(line, columns.size(), points.size())) done[r->first.index] = *r;
        }
        // A torn line is cut off, so that the lines appended next start on their own line.
        if (!fresh) {
          std::string text = Slurp(jfile);
          const auto last = text.find_last_of('\n');
          if (last + 1 != text.size()) fs::resize_file(jfile, last == std::string::npos ? 0 : last + 1, ec);
        }
      }
      fs::create_directories(partial, ec);
      if (ec) throw InputError("--out " + o.out, "", fmt::format("cannot create {}: {}", partial.string(), ec.message()));
      RemoveStaleTemporaries(final_dir.parent_path(), final_dir.filename().string());
      journal.Open(jfile);
      if (fresh) {
        fs::resize_file(jfile, 0, ec);
        journal.Append(nlohmann::json({{"schema", kJournalSchema}, {"fingerprint", fingerprint},
                                       {"spec", fs::absolute(o.spec).string()}, {"points", points.size()}})
                           .dump() + "\n");
      }
    } catch (const InputError&) {
      status = {2};
      cluster.Broadcast(status);
      throw;
    } catch (...) {
      status = {3};
      cluster.Broadcast(status);
      throw;
    }
  }
  cluster.Broadcast(status);
  if (status[0] != 0) return status[0];  // rank 0 reports
  std::vector<int> done_ids;
  for (const auto& [i, r] : done) done_ids.push_back(i);
  cluster.Broadcast(done_ids);
  const std::set<int> done_set(done_ids.begin(), done_ids.end());
  std::vector<const SweepPoint*> todo;
  for (const auto& p : points)
    if (!done_set.count(p.index)) todo.push_back(&p);
  // Points are dealt round-robin over ranks; each rank's threads take them in order.
  std::vector<const SweepPoint*> mine;
  std::size_t remote = 0;
  for (std::size_t k = 0; k < todo.size(); ++k) {
    if (static_cast<int>(k % cluster.size()) == cluster.rank()) mine.push_back(todo[k]);
    else remote += 1;
  }

  std::unique_ptr<Progress> progress;
  if (root && !o.quiet) {
    std::cerr << fmt::format("sweep {}: {} points ({} to run{}{}), {} thread{}{}\n", spec.name, points.size(),
                             todo.size(), done.empty() ? "" : fmt::format(", {} done before", done.size()),
                             spec.gains == "resynthesise" ? ", gains re-synthesised per point" : "", o.jobs,
                             o.jobs > 1 ? "s" : "",
                             cluster.distributed() ? fmt::format(" on each of {} MPI ranks", cluster.size()) : "");
    progress = std::make_unique<Progress>("sweep", points.size(), done.size());
  }
  std::mutex mutex;  // the journal, the results, MPI sends
  const int threads_wanted = std::max(1, std::min<int>(o.jobs, static_cast<int>(mine.size())));
  const bool threads_may_send = cluster.threads_may_send();
  std::vector<std::string> outbox;  // ranks > 0 without thread support: sent after the run
  auto on_result = [&](const SweepPointResult& r) {
    std::lock_guard<std::mutex> lock(mutex);
    const std::string line = JournalLine(r, cluster.rank());
    if (root) {
      journal.Append(line);
      done[r.index] = {r, 0};
      if (progress) progress->Tick(r.status);
    } else if (threads_may_send) {
      cluster.Send(line, 0);
    } else {
      outbox.push_back(line);
    }
  };
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < mine.size();) on_result(RunSweepPoint(ctx, *mine[k]));
  };
  std::vector<std::thread> pool;
  // Rank 0 receives on its main thread while its threads run its share.
  const bool inline_run = threads_wanted == 1 && !(root && cluster.distributed());
  if (inline_run) {
    worker();
  } else {
    for (int t = 0; t < threads_wanted; ++t) pool.emplace_back(worker);
  }
  if (root && cluster.distributed()) {
    for (std::size_t k = 0; k < remote; ++k) {
      int from = 0;
      const std::string line = cluster.Receive(&from);
      auto r = ParseJournalLine(line, columns.size(), points.size());
      if (!r) throw std::runtime_error(fmt::format("rank {} sent a result concord cannot read", from));
      std::lock_guard<std::mutex> lock(mutex);
      journal.Append(line);
      done[r->first.index] = *r;
      if (progress) progress->Tick(r->first.status);
    }
  }
  for (auto& t : pool) t.join();
  for (const auto& line : outbox) cluster.Send(line, 0);
  cluster.Barrier();
  if (!root) return 0;
  if (progress) progress->Finish();
  journal.Close();
  if (done.size() != points.size())
    throw std::runtime_error(fmt::format("{} of {} points have results", done.size(), points.size()));

  // Outputs, ordered by point index.
  std::vector<SweepPointResult> results;
  std::vector<int> ranks;
  for (auto& [i, r] : done) {
    results.push_back(r.first);
    ranks.push_back(r.second);
  }
  OutputDir out(o.out, o.force);
  std::string csv = CsvLine(columns) + "\n", jsonl, timings = "index,status,wall_s,rank\n";
  std::map<std::string, int> counts;
  double wall = 0.0;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& r = results[k];
    csv += CsvLine(r.cells) + "\n";
    jsonl += r.json + "\n";
    timings += fmt::format("{},{},{:.6f},{}\n", r.index, r.status, r.wall_s, ranks[k]);
    counts[r.status] += 1;
    wall += r.wall_s;
  }
  WriteText(out / "results.csv", csv);
  WriteText(out / "results.jsonl", jsonl);
  WriteText(out / "timings.csv", timings);
  nlohmann::json axes = nlohmann::json::array();
  for (const auto& a : spec.axes)
    axes.push_back({{"key", a.key}, {"kind", a.kind}, {"values", a.values}, {"from", a.from}, {"to", a.to},
                    {"n", a.n}, {"scale", a.scale}});
  const nlohmann::json doc = {
      {"schema", "concord.sweep/1"},
      {"name", spec.name},
      {"description", spec.description},
      {"spec_file", fs::absolute(o.spec).lexically_normal().string()},
      {"spec", YamlToJson(spec.yaml)},
      {"base", spec.base},
      {"laws", spec.laws},
      {"axes", axes},
      {"sets", spec.sets},
      {"samples", {{"method", spec.samples.method}, {"n", spec.samples.n}}},
      {"seed", spec.seed},
      {"gains", spec.gains},
      {"synthesis",
       {{"form", spec.synthesis.form}, {"objective", spec.synthesis.objective}, {"qmin", spec.synthesis.qmin},
        {"epsilon", spec.synthesis.epsilon}, {"normalise", spec.synthesis.normalise},
        {"backend", spec.synthesis.backend}, {"gain_convention", spec.synthesis.gain_convention}}},
      {"divergence_threshold", spec.divergence_threshold},
      {"analysis_dt", spec.analysis_dt},
      {"points", points.size()},
      {"status_counts", counts},
      {"columns", columns},
      {"column_definitions", SweepColumnDefinitions()},
      {"files",
       {{"results.csv", "one row per point, ordered by index; numbers written with 17 significant digits"},
        {"results.jsonl", "one JSON object per point, same order"},
        {"timings.csv", "wall time per point (not part of the results, so results compare bit for bit)"},
        {"heatmaps/", "SVG heat maps with their .dat and gnuplot .gp"},
        {"summary.html", "self-contained summary page"}}},
      {"options", {{"jobs", o.jobs}, {"ranks", cluster.size()}, {"resume", o.resume}, {"force", o.force},
                   {"plots", o.plots}}},
      {"base_scenario", ToJson(base)},
      {"versions", VersionsJson()}};
  WriteText(out / "sweep.json", doc.dump(2) + "\n");
  WriteSweepReport(out.path(), spec, columns, results, plots);
  out.Commit();
  std::error_code ec;
  fs::remove_all(partial, ec);
  if (!o.quiet)
    std::cout << fmt::format("sweep {}: {} points: {} ok, {} diverged, {} failed ({:.3g} s of point time)\n"
                             "results: {}\nsummary: {}\n",
                             spec.name, results.size(), counts["ok"], counts["diverged"], counts["failed"], wall,
                             (out.final_path() / "results.csv").string(), (out.final_path() / "summary.html").string());
  return 0;
}

}  // namespace

}  // namespace concord
