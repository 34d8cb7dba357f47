// Outputs are written to a temporary folder beside DIR and renamed into place when complete, so
// a failed or interrupted command leaves no half-written DIR.
#pragma once

#include <filesystem>
#include <string>

namespace concord {

class OutputDir {
 public:
  // Throws InputError when DIR exists (without force) or its parent cannot be written.
  OutputDir(const std::string& dir, bool force);
  ~OutputDir();  // removes the temporary folder unless committed
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::filesystem::path& path() const { return tmp_; }  // write here
  const std::filesystem::path& final_path() const { return dir_; }
  std::filesystem::path operator/(const std::string& name) const { return tmp_ / name; }
  void Commit();

 private:
  std::filesystem::path dir_, tmp_;
  bool force_ = false, committed_ = false;
};

// Writes text to a file; throws std::runtime_error on failure.
void WriteText(const std::filesystem::path& file, const std::string& text);

}  // namespace concord
