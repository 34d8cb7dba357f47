#include "studies/common/output_dir.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "solvers/common/errors.h"

namespace concord {

namespace fs = std::filesystem;

namespace {

// Every output folder carries this file, so --force only ever replaces concord's own outputs.
constexpr const char* kMarker = ".concord-output";

// The closest folder on the way to p that exists.
fs::path ExistingAncestor(fs::path p) {
  std::error_code ec;
  while (!p.empty() && !fs::exists(p, ec)) p = p.parent_path();
  return p.empty() ? fs::current_path() : p;
}

bool Contains(const fs::path& outer, const fs::path& inner) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end(); ++o, ++i)
    if (i == inner.end() || *o != *i) return false;
  return true;
}

}  // namespace

OutputDir::OutputDir(const std::string& dir, bool force) : force_(force) {
  if (dir.empty()) throw InputError("--out", "", "an output folder is required");
  const std::string flag = "--out " + dir;
  std::error_code ec;
  dir_ = fs::weakly_canonical(fs::absolute(fs::path(dir)), ec).lexically_normal();
  if (ec) dir_ = fs::absolute(fs::path(dir)).lexically_normal();
  if (dir_.filename().empty()) dir_ = dir_.parent_path();
  if (dir_ == dir_.root_path()) throw InputError(flag, "", "refusing to write into the root folder");
  if (fs::exists(dir_, ec)) {
    if (!fs::is_directory(dir_, ec)) throw InputError(flag, "", "exists and is not a folder");
    if (!force) throw InputError(flag, "", "the folder exists; pass --force to replace it");
    if (Contains(dir_, fs::current_path()))
      throw InputError(flag, "", "refusing to replace a folder that holds the working folder");
    const bool empty = fs::is_empty(dir_, ec);
    if (!empty && !fs::exists(dir_ / kMarker, ec))
      throw InputError(flag, "", fmt::format("the folder exists and is not a concord output (no {}); "
                                             "--force replaces only concord's own outputs", kMarker));
  }
  // The temporary folder sits beside DIR, or in DIR's closest existing ancestor until Commit
  // creates the missing folders: a failed run leaves no new folder behind.
  const fs::path home = ExistingAncestor(dir_.parent_path());
  if (!fs::is_directory(home, ec)) throw InputError(flag, "", fmt::format("{} is not a folder", home.string()));
  if (access(home.c_str(), W_OK) != 0)
    throw InputError(flag, "", fmt::format("the folder {} is not writable", home.string()));
  tmp_ = home / fmt::format(".{}.tmp-{}", dir_.filename().string(), getpid());
  fs::remove_all(tmp_, ec);
  fs::create_directory(tmp_, ec);
  if (ec) throw InputError(flag, "", fmt::format("cannot create {}: {}", tmp_.string(), ec.message()));
  std::ofstream(tmp_ / kMarker) << "This folder was written by concord; --force may replace it.\n";
}

OutputDir::~OutputDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
}

void OutputDir::Commit() {
  std::error_code ec;
  if (fs::exists(dir_, ec)) {
    if (!force_) throw std::runtime_error(dir_.string() + " appeared while running; not replaced");
    fs::remove_all(dir_, ec);
    if (ec) throw std::runtime_error("cannot remove " + dir_.string() + ": " + ec.message());
  }
  fs::create_directories(dir_.parent_path(), ec);
  if (ec) throw std::runtime_error("cannot create " + dir_.parent_path().string() + ": " + ec.message());
  fs::rename(tmp_, dir_, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp_.string() + " to " + dir_.string() + ": " + ec.message());
  committed_ = true;
}

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << text;
  out.close();
  if (!out) throw std::runtime_error("failed writing " + file.string());
}

}  // namespace concord
