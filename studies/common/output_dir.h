// Outputs are written to a temporary folder beside DIR and renamed into place when complete, so
// a failed, interrupted or killed command leaves no half-written DIR (docs/design.md, "Outputs").
#pragma once

#include <filesystem>
#include <string>

#include "solvers/common/errors.h"  // IoError: every write below throws it

namespace concord {

class OutputDir {
 public:
  // Checks DIR before any work and prepares the temporary folder; InputError (exit 2) naming the
  // path when DIR is empty, a symbolic link, a file, an existing folder without force, a folder
  // that is not concord's own with force, or below a file or an unwritable folder. Missing parent
  // folders are created by Commit only. Removes the temporary folders of dead runs beside it.
  // command: named in the folder's marker.
  OutputDir(const std::string& dir, bool force, const std::string& command = "");
  ~OutputDir();  // removes the temporary folder unless committed
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::filesystem::path& path() const { return tmp_; }  // write here
  const std::filesystem::path& final_path() const { return dir_; }
  std::filesystem::path operator/(const std::string& name) const { return tmp_ / name; }
  // Renames the temporary folder into place (replacing a forced DIR). Throws Interrupted when a
  // signal asked to stop first, so an interrupted run never publishes DIR.
  void Commit();

 private:
  std::filesystem::path dir_, tmp_;
  bool force_ = false, committed_ = false;
};

// The marker file every output folder holds, and its text for a command.
inline constexpr const char* kOutputMarker = ".concord-output";
std::string OutputMarkerText(const std::string& command);
// Empty when dir holds concord's marker: a regular file (not a symbolic link) whose text is one
// concord writes (this version's, or the one line of versions before the marker named its
// command). Otherwise why not, for the message.
std::string WhyNotConcordOutput(const std::filesystem::path& dir);
// Removes, in folder, the temporary folders (".NAME.tmp-PID", ".NAME.old-PID") of concord
// processes that are no longer running on this machine; a live run's folder is kept.
void RemoveDeadTemporaries(const std::filesystem::path& folder);

// Writes text to a file; throws IoError (exit 1) naming the file and the OS's reason on failure.
void WriteText(const std::filesystem::path& file, const std::string& text);
// Empty when path, its absolute form (the working folder's path before it) and the path it
// resolves to (symbolic links followed) are UTF-8; otherwise why not, for the command line's
// refusal (exit 2): concord writes these paths into its JSON outputs, which hold UTF-8 only, and
// a path with its bytes replaced would no longer name the file.
std::string WhyNotUtf8Path(const std::string& path);
// Creates folder and its missing parents; IoError naming it and the OS's reason on failure.
void CreateFolders(const std::filesystem::path& folder);
// Renames from to to; IoError naming both and the OS's reason on failure.
void RenamePath(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace concord
