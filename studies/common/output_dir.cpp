#include "studies/common/output_dir.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "solvers/common/interrupt.h"
#include "solvers/common/utf8.h"
#include "studies/common/common.h"

namespace concord {

namespace fs = std::filesystem;

namespace {

// The marker's first line, the same in every version; older versions wrote only this line.
constexpr const char* kMagic = "This folder was written by concord; --force may replace it.";
// The second line of this version's marker.
const std::regex kMarkerDetail(R"(concord\.output/1 command=[a-z]* version=[0-9A-Za-z.+-]+)");
// A temporary folder of a run: ".NAME.tmp-PID" (being written) or ".NAME.old-PID" (a forced DIR
// moved aside while its replacement is renamed in).
const std::regex kTemporary(R"(\..+\.(tmp|old)-([0-9]{1,9}))");

// The closest path on the way to p that is there (a folder, a file or a link, even dangling).
fs::path ExistingAncestor(fs::path p) {
  std::error_code ec;
  while (!p.empty() && fs::symlink_status(p, ec).type() == fs::file_type::not_found) p = p.parent_path();
  return p.empty() ? fs::current_path() : p;
}

bool Contains(const fs::path& outer, const fs::path& inner) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end(); ++o, ++i)
    if (i == inner.end() || *o != *i) return false;
  return true;
}

// The folder DIR names, without resolving DIR itself: a symbolic link at DIR is refused, not followed.
fs::path Resolve(const std::string& dir) {
  fs::path abs = fs::absolute(fs::path(dir)).lexically_normal();
  if (abs.filename().empty()) abs = abs.parent_path();
  std::error_code ec;
  fs::path parent = fs::weakly_canonical(abs.parent_path(), ec);
  if (ec) parent = abs.parent_path();
  return abs.filename().empty() ? parent : parent / abs.filename();
}

std::string LinkTarget(const fs::path& p) {
  std::error_code ec;
  const fs::path t = fs::read_symlink(p, ec);
  const bool there = fs::exists(p, ec);
  return fmt::format("{}{}", t.string(), there ? "" : ", which does not exist");
}

// DIR as it is now, refused when --force may not replace it.
void CheckExisting(const fs::path& dir, const std::string& flag, bool force) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (st.type() == fs::file_type::not_found) return;
  if (st.type() == fs::file_type::symlink)
    throw InputError(flag, "", fmt::format("{} is a symbolic link (to {}); give the output folder's own path",
                                           dir.string(), LinkTarget(dir)));
  if (st.type() != fs::file_type::directory)
    throw InputError(flag, "", fmt::format("{} exists and is not a folder", dir.string()));
  if (!force) throw InputError(flag, "", "the folder exists; pass --force to replace it");
  if (Contains(dir, fs::current_path()))
    throw InputError(flag, "", "refusing to replace a folder that holds the working folder");
  if (fs::is_empty(dir, ec)) return;
  const std::string why = WhyNotConcordOutput(dir);
  if (!why.empty())
    throw InputError(flag, "", fmt::format("{} is not a concord output ({}); --force replaces only concord's own "
                                           "outputs", dir.string(), why));
}

// Where the temporary folder goes (DIR's parent, or its closest existing ancestor), checked.
fs::path TemporaryHome(const fs::path& dir, const std::string& flag) {
  const fs::path home = ExistingAncestor(dir.parent_path());
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(home, ec);
  if (st.type() == fs::file_type::symlink && !fs::exists(home, ec))
    throw InputError(flag, "", fmt::format("{} is a symbolic link to {}", home.string(), LinkTarget(home)));
  if (!fs::is_directory(home, ec)) throw InputError(flag, "", fmt::format("{} is not a folder", home.string()));
  if (access(home.c_str(), W_OK | X_OK) != 0)
    throw InputError(flag, "", fmt::format("the folder {} is not writable", home.string()));
  return home;
}

bool ProcessIsGone(long pid) { return pid != getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

}  // namespace

std::string OutputMarkerText(const std::string& command) {
  return fmt::format("{}\nconcord.output/1 command={} version={}\n", kMagic, command, ConcordVersion());
}

std::string WhyNotConcordOutput(const fs::path& dir) {
  const fs::path marker = dir / kOutputMarker;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(marker, ec);
  if (st.type() == fs::file_type::not_found) return fmt::format("no {}", kOutputMarker);
  if (st.type() != fs::file_type::regular) return fmt::format("its {} is not a regular file", kOutputMarker);
  if (fs::file_size(marker, ec) > 4096) return fmt::format("its {} is not concord's", kOutputMarker);
  std::ifstream in(marker, std::ios::binary);
  std::string magic, detail, rest;
  const bool has_magic = static_cast<bool>(std::getline(in, magic)) && magic == kMagic && !in.eof();
  const bool legacy = has_magic && !std::getline(in, detail);
  const bool current = has_magic && !legacy && !in.eof() && std::regex_match(detail, kMarkerDetail) &&
                       !std::getline(in, rest);
  return legacy || current ? "" : fmt::format("its {} is not concord's", kOutputMarker);
}

void RemoveDeadTemporaries(const fs::path& folder) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (!std::regex_match(name, m, kTemporary)) continue;
    if (fs::symlink_status(e.path(), ec).type() != fs::file_type::directory) continue;
    if (!ProcessIsGone(std::stol(m[2].str()))) continue;
    // Only concord's: one with its marker, or empty (killed before the marker was written).
    if (!fs::is_empty(e.path(), ec) && !WhyNotConcordOutput(e.path()).empty()) continue;
    fs::remove_all(e.path(), ec);
  }
}

OutputDir::OutputDir(const std::string& dir, bool force, const std::string& command) : force_(force) {
  if (dir.empty()) throw InputError("--out", "", "an output folder is required (the path is empty)");
  const std::string flag = "--out " + dir;
  dir_ = Resolve(dir);
  if (dir_ == dir_.root_path()) throw InputError(flag, "", "refusing to write into the root folder");
  CheckExisting(dir_, flag, force);
  // The temporary folder sits beside DIR, or in DIR's closest existing ancestor until Commit
  // creates the missing folders: a failed run leaves no new folder behind.
  const fs::path home = TemporaryHome(dir_, flag);
  RemoveDeadTemporaries(home);
  tmp_ = home / fmt::format(".{}.tmp-{}", dir_.filename().string(), getpid());
  std::error_code ec;
  fs::remove_all(tmp_, ec);
  fs::create_directory(tmp_, ec);
  // Its parent was checked writable: a failure now is the disk's (exit 1), not the request's.
  if (ec) throw IoError("cannot create", tmp_.string(), ec.message());
  try {
    WriteText(tmp_ / kOutputMarker, OutputMarkerText(command));
  } catch (...) {
    fs::remove_all(tmp_, ec);  // a throwing constructor runs no destructor
    throw;
  }
}

OutputDir::~OutputDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
}

void OutputDir::Commit() {
  ThrowIfInterrupted();
  std::error_code ec;
  // A forced DIR is moved aside, the new one renamed in, then the old removed: DIR is at every
  // moment either the old output or the new one (a kill in between leaves .NAME.old-PID, which
  // the next command removes).
  fs::path aside;
  if (fs::symlink_status(dir_, ec).type() != fs::file_type::not_found) {
    if (!force_) throw IoError("cannot publish", dir_.string(), "it appeared while running; not replaced");
    const bool empty = fs::is_directory(fs::symlink_status(dir_, ec)) && fs::is_empty(dir_, ec);
    if (!empty && !WhyNotConcordOutput(dir_).empty())
      throw IoError("cannot publish", dir_.string(),
                    "it changed while running and is no longer a concord output; not replaced");
    aside = tmp_.parent_path() / fmt::format(".{}.old-{}", dir_.filename().string(), getpid());
    fs::remove_all(aside, ec);
    fs::rename(dir_, aside, ec);
    if (ec) throw IoError("cannot move aside", dir_.string(), ec.message());
  }
  fs::create_directories(dir_.parent_path(), ec);
  if (ec) throw IoError("cannot create", dir_.parent_path().string(), ec.message());
  fs::rename(tmp_, dir_, ec);
  if (ec) throw IoError("cannot rename " + tmp_.string() + " to", dir_.string(), ec.message());
  committed_ = true;
  if (!aside.empty()) fs::remove_all(aside, ec);
}

void WriteText(const fs::path& file, const std::string& text) {
  // POSIX calls, so that the reason is the OS's own (errno of the call that failed).
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw IoError::FromErrno("cannot write", file.string(), errno);
  std::size_t off = 0;
  while (off < text.size()) {
    const ssize_t w = ::write(fd, text.data() + off, text.size() - off);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) {
      const int err = errno;
      ::close(fd);
      throw IoError::FromErrno("cannot write", file.string(), err);
    }
    off += static_cast<std::size_t>(w);
  }
  if (::close(fd) != 0) throw IoError::FromErrno("cannot write", file.string(), errno);
}

namespace {

// path with each byte that is not UTF-8 written \xHH, so that the message itself is UTF-8.
std::string Escaped(const std::string& path) {
  std::string out;
  for (std::size_t at = 0; at < path.size();) {
    const std::size_t n = Utf8Length(path, at);
    if (n == 0) {
      out += fmt::format("\\x{:02X}", static_cast<unsigned char>(path[at]));
      ++at;
    } else {
      out.append(path, at, n);
      at += n;
    }
  }
  return out;
}

}  // namespace

std::string WhyNotUtf8Path(const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(fs::path(path), ec);
  const fs::path resolved = ec ? fs::path() : fs::weakly_canonical(absolute, ec);
  const std::pair<std::string, std::string> forms[] = {
      {path, ""},
      {absolute.string(), "its absolute path "},  // the working folder's bytes come in here
      {ec ? std::string() : resolved.string(), "the path it resolves to "},  // a symbolic link's target
  };
  for (const auto& [text, what] : forms) {
    const std::size_t at = FirstNonUtf8(text);
    if (at == std::string::npos) continue;
    return fmt::format("{}{} is not UTF-8 (byte 0x{:02X} at offset {}): concord writes the paths it reads and "
                       "writes into its JSON outputs, which hold UTF-8 only; rename the file or folder",
                       what, Escaped(text), static_cast<unsigned char>(text[at]), at);
  }
  return "";
}

void CreateFolders(const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw IoError("cannot create", folder.string(), ec.message());
}

void RenamePath(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw IoError("cannot rename " + from.string() + " to", to.string(), ec.message());
}

}  // namespace concord
