// Process isolation of third-party file parsers (bad input never crashes or hangs the caller): the
// medial_grasp_parser helper, started with posix_spawn, and its main().
#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "parser_process.hpp"

extern char** environ;

namespace medial_grasp {
namespace detail {
namespace {
// Exit codes of the helper when the work escaped with an exception.
constexpr int kExitOutOfMemory = 124;
constexpr int kExitException = 125;

// Address space mapped by this process now [bytes] (first field of /proc/self/statm, in pages);
// 0 when it cannot be read.
std::size_t mapped_bytes() {
  const int fd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char buf[128];
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 0) return 0;
  std::size_t pages = 0;
  for (ssize_t i = 0; i < n && buf[i] >= '0' && buf[i] <= '9'; ++i) pages = 10 * pages + static_cast<std::size_t>(buf[i] - '0');
  return pages * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}
}  // namespace

bool address_space_limit_enforced() {
  // GCC defines __SANITIZE_ADDRESS__; clang (14) only answers __has_feature(address_sanitizer).
#if defined(__SANITIZE_ADDRESS__)
  return false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
  return false;
#else
  return true;
#endif
#else
  return true;
#endif
}

bool read_exact(int fd, void* data, std::size_t n) {
  auto* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

bool write_exact(int fd, const void* data, std::size_t n) {
  const auto* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t r = ::write(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

namespace {
// Exit code of the helper when it was started with a wrong command line.
constexpr int kExitUsage = 126;
// File descriptor on which the helper writes its result.
constexpr int kResultFd = 3;
// The first file descriptor the helper does not inherit.
constexpr int kFirstClosedFd = 4;
// Anchor whose address locates this library's file (dladdr).
const char kLibraryAnchor = 0;

// A copy of `fd` numbered at least 10 and close-on-exec: dup2 in the spawn actions then never
// maps a descriptor onto itself (which would keep its close-on-exec flag).
int high_descriptor(int fd) {
  if (fd < 0) return fd;
  const int high = ::fcntl(fd, F_DUPFD_CLOEXEC, 10);
  ::close(fd);
  return high;
}

bool parse_unsigned(const char* text, unsigned long long max, unsigned long long* value) {
  if (text == nullptr || *text < '0' || *text > '9') return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (errno != 0 || *end != '\0' || v > max) return false;
  *value = v;
  return true;
}

// The self-test modes: what a broken third-party parser could do.
int selftest_hog() {
  std::vector<std::vector<char>> blocks;
  for (;;) {
    blocks.emplace_back(std::size_t{64} << 20, 'x');
    if (blocks.back()[12345] != 'x') return 1;  // keeps the allocations observable
  }
}
int selftest_spin() {
  volatile double x = 0;
  for (;;) x = x + 1.0;
}
}  // namespace

std::string parser_executable() {
  const char* override_path = std::getenv("MEDIAL_GRASP_PARSER");
  if (override_path != nullptr && *override_path != '\0') return override_path;
  Dl_info info{};
  if (::dladdr(&kLibraryAnchor, &info) == 0 || info.dli_fname == nullptr) return "";
  const std::string library = info.dli_fname;
  const std::size_t slash = library.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string(".") : library.substr(0, slash);
  const std::string exe = dir + "/medial_grasp_perception/medial_grasp_parser";
  return ::access(exe.c_str(), X_OK) == 0 ? exe : std::string();
}

int parser_process_main(int argc, char** argv) {
  // Descriptors the caller leaked without close-on-exec are not the parser's business.
  ::close_range(kFirstClosedFd, ~0u, 0);
  unsigned long long memory_bytes = 0;
  unsigned long long cpu_seconds = 0;
  if (argc < 4 || !parse_unsigned(argv[1], std::numeric_limits<std::size_t>::max() / 2, &memory_bytes) ||
      !parse_unsigned(argv[2], 86400, &cpu_seconds) || cpu_seconds == 0) {
    std::fprintf(stderr,
                 "usage: medial_grasp_parser <memory_bytes> <cpu_seconds> <mode> [arguments...]\n"
                 "  (started by libmedial_grasp_perception; writes its result to fd 3)\n");
    return kExitUsage;
  }
  // The budget comes on top of the address space the process maps now (libraries, heap): RLIMIT_AS
  // counts all of it. Skipped under AddressSanitizer (its shadow memory reserves terabytes of
  // address space); the CPU limit still holds there.
  if (memory_bytes > 0 && address_space_limit_enforced()) {
    const std::size_t limit = mapped_bytes() + static_cast<std::size_t>(memory_bytes);
    const rlimit as{limit, limit};
    ::setrlimit(RLIMIT_AS, &as);
  }
  const rlimit cpu{static_cast<rlim_t>(cpu_seconds), static_cast<rlim_t>(cpu_seconds + 1)};
  ::setrlimit(RLIMIT_CPU, &cpu);
  const std::string mode = argv[3];
  const std::vector<std::string> arguments(argv + 4, argv + argc);
  int code = kExitUsage;
  try {
    if (mode == "soup") {
      code = soup_parser_child(arguments, STDIN_FILENO, kResultFd);
    } else if (mode == "octomap-file" || mode == "octomap-blob") {
      code = octomap_parser_child(mode, arguments, STDIN_FILENO, kResultFd);
    } else if (mode == "selftest-crash") {
      ::raise(SIGSEGV);
    } else if (mode == "selftest-spin") {
      code = selftest_spin();
    } else if (mode == "selftest-hog") {
      code = selftest_hog();
    } else {
      std::fprintf(stderr, "medial_grasp_parser: unknown mode '%s'\n", mode.c_str());
    }
  } catch (const std::bad_alloc&) {
    code = kExitOutOfMemory;
  } catch (...) {
    code = kExitException;
  }
  ::close(kResultFd);
  return code;
}

Status run_isolated(const std::string& what, std::size_t memory_bytes, unsigned cpu_seconds,
                    const ParserRequest& request, Status (*read_result)(int fd, void* ctx), void* read_ctx) {
  const std::string exe = parser_executable();
  if (exe.empty()) {
    return Status(StatusCode::kInternal,
                  what + ": cannot find the parser helper medial_grasp_parser (expected in medial_grasp_perception/ "
                         "beside libmedial_grasp_perception; MEDIAL_GRASP_PARSER may name it)");
  }
  if (cpu_seconds == 0) cpu_seconds = 1;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    return Status(StatusCode::kInternal, what + ": cannot create a pipe for the parser process: " +
                                             std::strerror(errno));
  }
  const int read_fd = high_descriptor(fds[0]);
  const int write_fd = high_descriptor(fds[1]);
  // The input goes through an anonymous in-memory file, so a helper that never reads cannot
  // block this process on a full pipe.
  int input_fd = -1;
  if (request.input != nullptr) {
    input_fd = ::memfd_create("medial_grasp_parser_input", MFD_CLOEXEC);
    if (input_fd >= 0 && (!write_exact(input_fd, request.input->data(), request.input->size()) ||
                          ::lseek(input_fd, 0, SEEK_SET) != 0)) {
      ::close(input_fd);
      input_fd = -1;
    }
  } else {
    input_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  }
  input_fd = high_descriptor(input_fd);
  if (read_fd < 0 || write_fd < 0 || input_fd < 0) {
    const std::string reason = std::strerror(errno);
    for (const int fd : {read_fd, write_fd, input_fd}) {
      if (fd >= 0) ::close(fd);
    }
    return Status(StatusCode::kInternal, what + ": cannot prepare the parser process's input and output: " + reason);
  }
  std::vector<std::string> words{exe, std::to_string(memory_bytes), std::to_string(cpu_seconds), request.mode};
  words.insert(words.end(), request.arguments.begin(), request.arguments.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(&w[0]);
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, input_fd, STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, write_fd, kResultFd);
  // Third-party parsers print their own diagnostics (octomap to stderr); the status carries what
  // matters. MEDIAL_GRASP_PARSER_STDERR=1 keeps them, e.g. to read a sanitizer report.
  if (std::getenv("MEDIAL_GRASP_PARSER_STDERR") == nullptr) {
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  }
  pid_t pid = -1;
  const int spawn_error = ::posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(write_fd);
  ::close(input_fd);
  if (spawn_error != 0) {
    ::close(read_fd);
    return Status(StatusCode::kInternal,
                  what + ": cannot start the parser helper " + exe + ": " + std::strerror(spawn_error));
  }
  // The parent reads with a wall-clock bound as well, in case the child blocks.
  Status result;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(4 * cpu_seconds + 10);
  pollfd pfd{read_fd, POLLIN, 0};
  bool timed_out = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    const int r = ::poll(&pfd, 1, static_cast<int>(left.count()));
    if (r < 0 && errno == EINTR) continue;
    if (r != 0) break;
  }
  if (timed_out) {
    ::kill(pid, SIGKILL);
  } else {
    result = read_result(read_fd, read_ctx);
  }
  ::close(read_fd);
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  std::ostringstream msg;
  if (timed_out) {
    msg << what << ": the parser did not finish within " << 4 * cpu_seconds + 10
        << " s and was killed; the file is malformed or too large";
    return Status(StatusCode::kInvalidInput, msg.str());
  }
  if (WIFSIGNALED(wstatus)) {
    const int sig = WTERMSIG(wstatus);
    if (sig == SIGXCPU || sig == SIGKILL) {
      msg << what << ": the parser exceeded its CPU limit of " << cpu_seconds << " s (signal " << sig
          << "); the file is malformed or too large";
      return Status(StatusCode::kInvalidInput, msg.str());
    }
    msg << what << ": the file parser crashed (signal " << sig << ", " << ::strsignal(sig)
        << "); the file is malformed or too large";
    return Status(StatusCode::kInvalidInput, msg.str());
  }
  if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == kExitOutOfMemory) {
    msg << what << ": the parser ran out of memory (limit " << (memory_bytes >> 20)
        << " MiB); the file is too large or its counts lie";
    return Status(StatusCode::kInvalidInput, msg.str());
  }
  if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == kExitException) {
    msg << what << ": the parser failed with an unexpected exception";
    return Status(StatusCode::kInternal, msg.str());
  }
  if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == kExitUsage) {
    msg << what << ": the parser helper " << exe << " refused its command line (mode '" << request.mode
        << "'); it does not match this library";
    return Status(StatusCode::kInternal, msg.str());
  }
  if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) != 0 && result.ok()) {
    msg << what << ": the parser process failed with exit code " << WEXITSTATUS(wstatus);
    return Status(StatusCode::kInternal, msg.str());
  }
  return result;
}

}  // namespace detail
}  // namespace medial_grasp
