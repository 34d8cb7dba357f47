#include "studies/output_dir.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "lib/errors.h"

namespace concord {

namespace fs = std::filesystem;

OutputDir::OutputDir(const std::string& dir, bool force) : force_(force) {
  if (dir.empty()) throw InputError("--out", "", "an output folder is required");
  dir_ = fs::absolute(fs::path(dir)).lexically_normal();
  if (dir_.filename().empty()) dir_ = dir_.parent_path();
  std::error_code ec;
  if (fs::exists(dir_, ec) && !force)
    throw InputError("--out " + dir, "", "the folder exists; pass --force to replace it");
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw InputError("--out " + dir, "", "exists and is not a folder");
  const fs::path parent = dir_.parent_path();
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent))
    throw InputError("--out " + dir, "", fmt::format("cannot create the parent folder {}: {}", parent.string(), ec.message()));
  if (access(parent.c_str(), W_OK) != 0)
    throw InputError("--out " + dir, "", fmt::format("the folder {} is not writable", parent.string()));
  tmp_ = parent / fmt::format(".{}.tmp-{}", dir_.filename().string(), getpid());
  fs::remove_all(tmp_, ec);
  fs::create_directory(tmp_, ec);
  if (ec) throw InputError("--out " + dir, "", fmt::format("cannot create {}: {}", tmp_.string(), ec.message()));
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
