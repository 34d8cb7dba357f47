// A sweep's journal, so that a killed sweep resumes where it stopped.
//
// It lives in DIR's in-progress folder, PARENT/.NAME.sweep-partial/journal.jsonl (a fixed name
// beside DIR, so a later --resume finds it whatever the process id). Its first line names the
// sweep (a fingerprint of the points, the columns and the base scenario); each further line is one
// finished point, written by one write(2) on an O_APPEND descriptor and fdatasync'ed. A kill loses
// at most the points in flight and perhaps a torn last line, which resume ignores.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "studies/sweep/point.h"
#include "studies/sweep/spec.h"

namespace concord {

// What identifies a sweep's results: its points, columns, policies and the base's files.
std::string SweepFingerprint(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                             const std::vector<std::string>& columns, const std::string& gains_file);

// One finished point and the rank that ran it.
struct JournalEntry {
  SweepPointResult result;
  int rank = 0;
};
// With its newline. A result's robots_csv travels in the line from another rank; rank 0 writes it
// to the journal folder (JournalRobotsCsv) and journals the line without it.
std::string JournalLine(const SweepPointResult& r, int rank);
std::filesystem::path JournalRobotsCsv(const std::filesystem::path& partial, int index);
// A journal line back into an entry; empty for a torn or foreign line (wrong fields, an index
// outside the points, a row of another width, an unknown status).
std::optional<JournalEntry> ParseJournalLine(const std::string& line, std::size_t ncols, std::size_t npoints);

// The journal file, appended line by line.
class JournalFile {
 public:
  JournalFile() = default;
  ~JournalFile();
  JournalFile(const JournalFile&) = delete;
  JournalFile& operator=(const JournalFile&) = delete;
  void Open(const std::filesystem::path& file);
  void Close();
  // One write(2) per line (O_APPEND), then fdatasync: a kill leaves whole lines and at most a
  // torn last one. IoError naming the journal when the write fails (the line is cut off again).
  void Append(const std::string& line);

 private:
  [[noreturn]] void Fail(off_t start, int err);
  int fd_ = -1;
  std::filesystem::path path_;  // named when a write fails
};

// The journal folder's lock, held while the sweep runs (a second sweep of the same DIR is refused).
struct JournalLock {
  JournalLock() = default;
  ~JournalLock();
  JournalLock(const JournalLock&) = delete;
  JournalLock& operator=(const JournalLock&) = delete;
  void Release();
  int fd = -1;
};

// Where a sweep writes, and what an interrupted run of it left.
struct SweepJournalRequest {
  std::string out;        // --out DIR
  std::string spec_file;  // recorded in the journal's first line
  bool force = false, resume = false;
  std::string fingerprint;
  std::size_t columns = 0, points = 0;
};
struct SweepJournal {
  std::filesystem::path final_dir, partial;
  std::map<int, JournalEntry> done;  // point index -> entry (from a resumed journal)
  JournalLock lock;                  // PARTIAL/lock, taken before the journal is read
  JournalFile file;
};
// Checks DIR as every command does, finds (--resume) or starts the journal and opens it for
// appending, holding its folder's lock. InputError: DIR refused, the journal in use by a running
// sweep (its process id named), an interrupted sweep present without --resume or --force, a
// journal of another sweep.
void OpenSweepJournal(const SweepJournalRequest& req, SweepJournal& journal);

}  // namespace concord
