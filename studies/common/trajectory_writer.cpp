#include "studies/common/trajectory_writer.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "lib/network/state_layout.h"
#include "studies/common/output_dir.h"
#include "studies/common/shortest_number.h"
#include "studies/common/common.h"
#include "studies/common/trajectory_hdf5.h"

namespace concord {

std::string TrajectoryColumns::StateName(int k) const {
  static const char* names[] = {"px", "py", "vx", "vy"};
  return n == 4 ? names[k] : fmt::format("x{}", k);
}

std::string TrajectoryColumns::InputName(int k) const {
  static const char* names[] = {"ux", "uy"};
  return m == 2 ? names[k] : fmt::format("u{}", k);
}

std::vector<std::string> TrajectoryColumns::StateColumns() const {
  std::vector<std::string> c;
  for (int k = 0; k < n; ++k) c.push_back("leader_" + StateName(k));
  for (int i : robots)
    for (int k = 0; k < n; ++k) c.push_back(fmt::format("r{}_{}", i, StateName(k)));
  for (int i : robots)
    for (const auto& a : adaptive_names) c.push_back(fmt::format("r{}_{}", i, a));
  return c;
}

std::vector<std::string> TrajectoryColumns::InputColumns() const {
  std::vector<std::string> c;
  for (int i : robots)
    for (int k = 0; k < m; ++k) c.push_back(fmt::format("r{}_{}", i, InputName(k)));
  return c;
}

std::string TrajectoryColumns::CsvHeader() const {
  std::string out = "t";
  for (int k = 0; k < n; ++k) out += ",leader_" + StateName(k);
  for (int i : robots) {
    for (int k = 0; k < n; ++k) out += fmt::format(",r{}_{}", i, StateName(k));
    for (int k = 0; k < m; ++k) out += fmt::format(",r{}_{}", i, InputName(k));
    for (const auto& a : adaptive_names) out += fmt::format(",r{}_{}", i, a);
  }
  return out + "\n";
}

std::size_t TrajectoryColumns::Values() const {
  return 1 + static_cast<std::size_t>(n) + robots.size() * static_cast<std::size_t>(n + m + na);
}

TrajectoryColumns ColumnsOf(const Scenario& s, const SimulationResult& r) {
  TrajectoryColumns c;
  c.n = r.n;
  c.m = r.m;
  c.na = static_cast<int>(r.adaptive_names.size());
  c.adaptive_names = r.adaptive_names;
  c.robots = s.output.robots;
  if (c.robots.empty())
    for (int i = 1; i <= r.followers; ++i) c.robots.push_back(i);
  return c;
}

TrajectoryFormat ChosenFormat(const Scenario& s, const TrajectoryColumns& c) {
  if (s.output.format != TrajectoryFormat::kAuto) return s.output.format;
  const double rows = std::floor(s.horizon / s.integrator.output_dt / static_cast<double>(s.output.decimate)) + 1;
  return rows * static_cast<double>(c.Values()) > OutputOptions::kAutoHdf5Values ? TrajectoryFormat::kHdf5
                                                                                 : TrajectoryFormat::kCsv;
}

std::string TrajectoryFileName(TrajectoryFormat format) {
  return format == TrajectoryFormat::kHdf5 ? "trajectory.h5" : "trajectory.csv";
}

void TrajectoryWriter::WriteAll(const SimulationResult& r) {
  const Trajectory& tr = r.trajectory;
  Begin(r);
  for (std::size_t k = 0; k < tr.size(); ++k)
    Sample(tr.t[k], tr.y.data() + k * tr.state_size, tr.u.data() + k * tr.inputs,
           tr.q.data() + k * tr.quadratures);
  Finish();
}

namespace {

// trajectory.csv: each number in fmt's shortest round-trip form (WriteShortest), rows formatted
// straight into a buffer of about a megabyte plus one row, handed to stdio whenever it passes a
// megabyte (no string of the whole file, no per-number iterator or bounds check).
class CsvWriter final : public TrajectoryWriter {
 public:
  CsvWriter(const std::filesystem::path& file, const Scenario& s)
      : path_(file), s_(s), file_(std::fopen(file.c_str(), "wb")) {
    if (!file_) throw IoError::FromErrno("cannot write", path_.string(), errno);
  }
  ~CsvWriter() override {
    try {
      Finish();
    } catch (const std::exception&) {
    }
  }

  void Begin(const SimulationResult& r) override {
    c_ = ColumnsOf(s_, r);
    layout_ = StateLayoutOf(r);
    const std::string header = c_.CsvHeader();
    buf_.assign(kFlushBytes + std::max(header.size(), c_.Values() * (kShortestMaxChars + 1) + 1), '\0');
    end_ = std::copy(header.begin(), header.end(), buf_.data());
    if (Used() >= kFlushBytes) Flush();
  }

  void Sample(double t, const double* y, const double* u, const double*) override {
    if (k_++ % s_.output.decimate != 0) return;
    char* out = WriteShortest(t, end_);  // the buffer holds a row of the longest numbers (Begin)
    auto put = [&out](double v) {
      *out++ = ',';
      out = WriteShortest(v, out);
    };
    for (int k = 0; k < c_.n; ++k) put(y[layout_.Leader(k)]);
    for (int i : c_.robots) {
      for (int k = 0; k < c_.n; ++k) put(y[layout_.Robot(i, k)]);
      for (int k = 0; k < c_.m; ++k) put(u[(i - 1) * c_.m + k]);
      for (int a = 0; a < c_.na; ++a) put(y[layout_.Adaptive(i, a)]);
    }
    *out++ = '\n';
    end_ = out;
    if (Used() >= kFlushBytes) Flush();
  }

  void Finish() override {
    if (!file_) return;
    Flush();
    const bool failed = std::ferror(file_) != 0;
    errno = 0;
    const bool closed = std::fclose(file_) == 0;
    const int err = errno;
    file_ = nullptr;
    if (failed || !closed) throw Failed(err);
  }

 private:
  static constexpr std::size_t kFlushBytes = 1 << 20;
  std::size_t Used() const { return static_cast<std::size_t>(end_ - buf_.data()); }
  void Flush() {
    const std::size_t used = Used();
    end_ = buf_.data();
    if (!file_ || !used) return;
    errno = 0;
    if (std::fwrite(buf_.data(), 1, used, file_) != used) {
      const int err = errno;
      std::fclose(file_);  // once: the destructor's Finish finds nothing left to write
      file_ = nullptr;
      throw Failed(err);
    }
  }
  IoError Failed(int err) const {
    return err ? IoError::FromErrno("cannot write", path_.string(), err)
               : IoError("cannot write", path_.string(), "the C library reported a write error");
  }

  std::filesystem::path path_;
  const Scenario& s_;
  std::FILE* file_;
  TrajectoryColumns c_;
  StateLayout layout_{0, 0, 0};
  std::vector<char> buf_;
  char* end_ = nullptr;  // of what buf_ holds
  long k_ = 0;  // grid points seen
};

// Chooses the format when the run's sizes are known (Begin), then hands every call on.
class ChosenWriter final : public TrajectoryWriter {
 public:
  ChosenWriter(std::filesystem::path dir, const Scenario& s) : dir_(std::move(dir)), s_(s) {}
  void Begin(const SimulationResult& r) override {
    const TrajectoryFormat format = ChosenFormat(s_, ColumnsOf(s_, r));
    const std::filesystem::path file = dir_ / TrajectoryFileName(format);
    if (format == TrajectoryFormat::kHdf5) {
      inner_ = MakeHdf5Writer(file, s_);
    } else {
      inner_ = std::make_unique<CsvWriter>(file, s_);
    }
    inner_->Begin(r);
  }
  void Sample(double t, const double* y, const double* u, const double* q) override {
    inner_->Sample(t, y, u, q);
  }
  void Finish() override {
    if (inner_) inner_->Finish();
  }

 private:
  std::filesystem::path dir_;
  const Scenario& s_;
  std::unique_ptr<TrajectoryWriter> inner_;
};

}  // namespace

std::unique_ptr<TrajectoryWriter> TrajectoryWriter::Make(const std::filesystem::path& dir, const Scenario& s) {
  return std::make_unique<ChosenWriter>(dir, s);
}

}  // namespace concord
