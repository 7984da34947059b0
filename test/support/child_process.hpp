#pragma once

// A child process of a test, and reading the files it writes.

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace test_support {

/// The whole content of the file `path`; empty when it cannot be read.
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A child process running `command` under /bin/sh (a program and its arguments, quoted by the
/// caller), with stdout and stderr in the file `log`. The destructor kills it (after SIGCONT, should
/// it be stopped) and reaps it unless it has been seen to exit.
class ChildProcess {
 public:
  using Clock = std::chrono::steady_clock;

  ChildProcess(const std::string& command, const std::filesystem::path& log) : log_(log) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const std::string cmd = "exec " + command + " >'" + log.string() + "' 2>&1";
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~ChildProcess() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGCONT);
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The process id (-1 when fork failed).
  pid_t pid() const { return pid_; }
  /// Everything the process has written so far.
  std::string log() const { return read_text(log_); }
  /// How many times `text` occurs in the log.
  int occurrences(const std::string& text) const {
    const std::string s = log();
    int n = 0;
    for (std::size_t p = s.find(text); p != std::string::npos; p = s.find(text, p + 1)) ++n;
    return n;
  }
  /// Waits until the log contains `text` at least `count` times; false on timeout.
  bool wait_for(const std::string& text, std::chrono::seconds timeout, int count = 1) const {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      if (occurrences(text) >= count) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  /// Sends `sig` to the process.
  void signal(int sig) const { ::kill(pid_, sig); }
  /// Waits for the exit; the exit status, or -1 on timeout or death by a signal.
  int wait(std::chrono::seconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }
  /// SIGINT, then the exit status as wait() gives it (20 s).
  int interrupt() {
    signal(SIGINT);
    return wait(std::chrono::seconds(20));
  }
  /// SIGKILL, and reaps the process.
  void kill_now() {
    signal(SIGKILL);
    wait(std::chrono::seconds(10));
  }

 private:
  std::filesystem::path log_;
  pid_t pid_ = -1;
  bool exited_ = false;
};

}  // namespace test_support
