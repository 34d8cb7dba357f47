// Tests that stop concord part-way: start it as a child process (optionally under a file size
// limit), wait for something it writes to appear, signal it, and read how it ended. Waits poll
// for a file or a line, bounded generously; nothing depends on how fast the machine is.
#pragma once

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "concord_cli.h"

namespace concord_test {

struct Ended {
  bool signaled = false;  // killed by a signal (then code is the signal)
  int code = -1;          // the exit code, or the signal
};

// concord with args, stdout and stderr to out_file and err_file. file_size_limit >= 0: the child
// runs under RLIMIT_FSIZE of that many bytes with SIGXFSZ ignored (a write beyond it fails, EFBIG).
inline pid_t StartConcord(const std::vector<std::string>& args, const fs::path& out_file, const fs::path& err_file,
                          long file_size_limit = -1) {
  std::fflush(nullptr);  // the child must not flush the parent's buffered output
  const pid_t pid = fork();
  if (pid != 0) return pid;
  if (!std::freopen(out_file.c_str(), "w", stdout) || !std::freopen(err_file.c_str(), "w", stderr)) _exit(126);
  if (file_size_limit >= 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{static_cast<rlim_t>(file_size_limit), static_cast<rlim_t>(file_size_limit)};
    if (setrlimit(RLIMIT_FSIZE, &lim) != 0) _exit(126);
  }
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(kConcord.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(kConcord.c_str(), argv.data());
  _exit(127);
}

inline Ended WaitFor(pid_t pid) {
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  Ended e;
  e.signaled = WIFSIGNALED(st);
  e.code = e.signaled ? WTERMSIG(st) : WEXITSTATUS(st);
  return e;
}

// Polls until ready() holds (true) or the child has ended or 300 s have passed (false). A child
// that ended is not reaped: WaitFor still reads how.
inline bool PollUntil(pid_t pid, const std::function<bool()>& ready) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (std::chrono::steady_clock::now() < deadline) {
    if (ready()) return true;
    siginfo_t info{};
    if (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid)
      return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// The lines of a file (a journal being appended: a torn last line included).
inline std::size_t CountLines(const fs::path& file) {
  const std::string s = Slurp(file);
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// Starts concord with `args` and SIGKILLs it once `journal` holds `lines` lines; true when that
// kill ended it (false: it could not start, or it ended first).
inline bool KilledOnceJournalled(const std::vector<std::string>& args, const fs::path& journal, std::size_t lines) {
  const pid_t pid = StartConcord(args, "/dev/null", "/dev/null");
  if (pid <= 0) return false;
  const bool caught = PollUntil(pid, [&] { return CountLines(journal) >= lines; });
  const bool killed = caught && kill(pid, SIGKILL) == 0;
  return WaitFor(pid).signaled && killed;
}

// The entries of folder whose names start with prefix (temporary folders left beside DIR).
inline std::vector<fs::path> EntriesStartingWith(const fs::path& folder, const std::string& prefix) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path());
  return out;
}

}  // namespace concord_test
