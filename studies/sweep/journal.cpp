#include "studies/sweep/journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "solvers/common/errors.h"
#include "studies/common/output_dir.h"
#include "studies/sweep/columns.h"
#include "studies/sweep/status.h"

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

// Takes the lock of the journal folder (PARTIAL/lock): a POSIX record lock, which the kernel
// releases when the process ends however it ends, so a killed sweep never leaves it stale.
// InputError naming the journal and the holder's process id when another sweep holds it.
void TakeLock(const fs::path& partial, const std::string& out, JournalLock& lock) {
  lock.Release();
  const fs::path file = partial / "lock";
  lock.fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock.fd < 0) throw IoError::FromErrno("cannot open", file.string(), errno);  // the folder was checked writable
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  if (::fcntl(lock.fd, F_SETLK, &fl) == 0) {
    // The process id, for people reading the folder; the message asks the kernel (F_GETLK).
    const std::string pid = std::to_string(getpid()) + "\n";
    if (::ftruncate(lock.fd, 0) == 0) {
      [[maybe_unused]] const ssize_t written = ::pwrite(lock.fd, pid.data(), pid.size(), 0);
    }
    return;
  }
  struct flock who {};
  who.l_type = F_WRLCK;
  who.l_whence = SEEK_SET;
  const long holder = ::fcntl(lock.fd, F_GETLK, &who) == 0 && who.l_type != F_UNLCK ? who.l_pid : -1;
  lock.Release();
  throw InputError("--out " + out, "",
                   fmt::format("the sweep journal {} is in use by a running concord sweep (process {}); wait for it "
                               "to end, or stop it",
                               (partial / "journal.jsonl").string(), holder < 0 ? std::string("unknown") : std::to_string(holder)));
}

// Reads an interrupted sweep's journal into journal.done. False when it holds no complete first
// line (start afresh); InputError when that line names another sweep.
bool ReadJournal(const fs::path& file, const SweepJournalRequest& req, SweepJournal& journal) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline: a torn last line
    if (header) {
      if (auto e = ParseJournalLine(line, req.columns, req.points)) journal.done[e->result.index] = *e;
      continue;
    }
    nlohmann::json h;
    try {
      h = nlohmann::json::parse(line);
    } catch (const std::exception&) {
    }
    if (!h.is_object() || h.value("schema", "") != kJournalSchema || h.value("fingerprint", "") != req.fingerprint)
      throw InputError("--resume", "",
                       fmt::format("the interrupted sweep in {} is not of this spec (its points, columns or "
                                   "base scenario differ): pass --force without --resume to start over",
                                   journal.partial.string()));
    header = true;
  }
  return header;
}

// A torn last line is cut off, so that the lines appended next start on their own line.
void CutTornLine(const fs::path& file) {
  const std::string text = Slurp(file);
  const auto last = text.find_last_of('\n');
  std::error_code ec;
  if (last + 1 != text.size()) fs::resize_file(file, last == std::string::npos ? 0 : last + 1, ec);
}

}  // namespace

std::string SweepFingerprint(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                             const std::vector<std::string>& columns, const std::string& gains_file) {
  std::string text = std::string(ToString(spec.gains)) + "|" + ExactNumber(spec.divergence_threshold) + "|" + ExactNumber(spec.analysis_dt) +
                     "|" + spec.synthesis.form + "|" + spec.synthesis.objective + "|" +
                     ExactNumber(spec.synthesis.qmin) + "|" + ExactNumber(spec.synthesis.epsilon) + "|" +
                     spec.synthesis.backend + "|" + spec.synthesis.gain_convention +
                     (spec.synthesis.normalise ? "|n" : "|-");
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
  nlohmann::json j = {{"index", r.index}, {"status", ToString(r.status)}, {"cells", r.cells},
                      {"json", r.json},   {"wall_s", r.wall_s}, {"rank", rank}};
  if (!r.robots_csv.empty()) j["robots_csv"] = r.robots_csv;  // between ranks only: rank 0 writes it out
  return j.dump() + "\n";
}

fs::path JournalRobotsCsv(const fs::path& partial, int index) { return partial / SweepRobotsCsvName(index); }

std::optional<JournalEntry> ParseJournalLine(const std::string& line, std::size_t ncols, std::size_t npoints) {
  try {
    const auto j = nlohmann::json::parse(line);
    JournalEntry e;
    SweepPointResult& r = e.result;
    r.index = j.at("index").get<int>();
    const auto status = ParsePointStatus(j.at("status").get<std::string>());
    if (!status) return std::nullopt;
    r.status = *status;
    r.cells = j.at("cells").get<std::vector<std::string>>();
    r.json = j.at("json").get<std::string>();
    r.wall_s = j.at("wall_s").get<double>();
    r.robots_csv = j.value("robots_csv", "");
    e.rank = j.value("rank", 0);
    if (r.index < 0 || static_cast<std::size_t>(r.index) >= npoints || r.cells.size() != ncols) return std::nullopt;
    return e;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

JournalLock::~JournalLock() { Release(); }

void JournalLock::Release() {
  if (fd >= 0) ::close(fd);  // closing the descriptor drops the record lock
  fd = -1;
}

JournalFile::~JournalFile() { Close(); }

void JournalFile::Open(const fs::path& file) {
  path_ = file;
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError::FromErrno("cannot open", file.string(), errno);
}

void JournalFile::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void JournalFile::Append(const std::string& line) {
  // A line is in the journal whole or not at all: on a failed write (a full disk, EFBIG) the
  // file is cut back to where the line began, so the journal still holds whole points only.
  const off_t start = ::lseek(fd_, 0, SEEK_END);
  std::size_t off = 0;
  while (off < line.size()) {
    const ssize_t w = ::write(fd_, line.data() + off, line.size() - off);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) Fail(start, errno);
    off += static_cast<std::size_t>(w);
  }
  if (::fdatasync(fd_) != 0 && errno != EINVAL && errno != EROFS) Fail(start, errno);  // EINVAL: no sync here
}

void JournalFile::Fail(off_t start, int err) {
  if (start >= 0 && ::ftruncate(fd_, start) != 0) {
    // The cut failed too: a resume cuts a torn last line itself (ReadJournal, CutTornLine).
  }
  throw IoError::FromErrno("cannot write", path_.string(), err);
}

void OpenSweepJournal(const SweepJournalRequest& req, SweepJournal& journal) {
  {
    OutputDir probe(req.out, req.force, "sweep");  // the checks of every command; removed at once
    journal.final_dir = probe.final_path();
  }
  const fs::path& dir = journal.final_dir;
  journal.partial = dir.parent_path() / fmt::format(".{}.sweep-partial", dir.filename().string());
  const fs::path file = journal.partial / "journal.jsonl";
  std::error_code ec;
  // A running sweep's journal is never read, replaced or discarded by another.
  if (fs::is_directory(journal.partial, ec)) TakeLock(journal.partial, req.out, journal.lock);
  if (fs::exists(journal.partial, ec) && !req.resume) {
    if (!req.force)
      throw InputError("--out " + req.out, "",
                       fmt::format("an interrupted sweep of this folder is in {}: pass --resume to continue it, "
                                   "or --force to start over",
                                   journal.partial.string()));
    journal.lock.Release();
    fs::remove_all(journal.partial, ec);
  }
  const bool fresh = !(req.resume && fs::exists(file, ec) && ReadJournal(file, req, journal));
  if (!fresh) CutTornLine(file);
  fs::create_directories(journal.partial, ec);
  if (ec) throw IoError("cannot create", journal.partial.string(), ec.message());  // its parent was checked writable
  if (journal.lock.fd < 0) TakeLock(journal.partial, req.out, journal.lock);
  journal.file.Open(file);
  if (!fresh) return;
  fs::resize_file(file, 0, ec);
  try {
    journal.file.Append(nlohmann::json({{"schema", kJournalSchema}, {"fingerprint", req.fingerprint},
                                        {"spec", fs::absolute(req.spec_file).string()}, {"points", req.points}})
                            .dump() +
                        "\n");
  } catch (const IoError&) {
    // A journal without its first line holds nothing to resume: leave no folder behind.
    journal.file.Close();
    journal.lock.Release();
    fs::remove_all(journal.partial, ec);
    throw;
  }
}

}  // namespace concord
