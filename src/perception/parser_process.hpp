#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "medial_grasp/interfaces/status.hpp"

namespace medial_grasp {
namespace detail {

/// What the parser helper process (`medial_grasp_parser`) is asked to do: `mode` and its
/// arguments (its command line after the limits), and bytes it reads on its standard input
/// (nullptr: none). Modes are listed in parser_process_main().
struct ParserRequest {
  std::string mode;
  std::vector<std::string> arguments;
  const std::string* input = nullptr;
};

/// Runs `request` in a freshly executed `medial_grasp_parser` process (posix_spawn, not fork: the
/// callers are often multithreaded, and a forked child of a multithreaded process may find a lock
/// held forever: clang 14's AddressSanitizer allocator, for one). The helper applies the
/// address-space limit (`memory_bytes` above what it maps at start, 0: none; skipped under
/// sanitizers) and the CPU limit itself and writes its result to file descriptor 3;
/// `read_result` runs here with the read end and must read with bounded sizes. A wall-clock bound
/// of 4 × cpu_seconds + 10 s kills a blocked helper. The returned status names `what` and explains
/// crashes, limits and a missing helper: a crash, a limit or the wall-clock kill is
/// kInvalidInput (the file's fault, not a planner time budget), a missing or refusing helper
/// kInternal. Never throws.
Status run_isolated(const std::string& what, std::size_t memory_bytes, unsigned cpu_seconds,
                    const ParserRequest& request, Status (*read_result)(int fd, void* ctx), void* read_ctx);

/// Path of the helper executable: $MEDIAL_GRASP_PARSER when set, else
/// `<directory of libmedial_grasp_perception>/medial_grasp_perception/medial_grasp_parser` (the
/// layout of both the build tree and the install tree). Empty when it cannot be located.
std::string parser_executable();

/// The helper's main(): `medial_grasp_parser <memory_bytes> <cpu_seconds> <mode> <arguments...>`.
/// Modes: `soup <format> <path>` (CGAL polygon soup, soup_reader.cpp), `octomap-file <ext> <path>`
/// and `octomap-blob <binary> <resolution>` with the node data on stdin (occupancy_map.cpp), and
/// `selftest-crash`, `selftest-spin`, `selftest-hog` (a segfault, a CPU hog and an allocation storm,
/// for the isolation tests). Writes the mode's result to fd 3; returns the process exit code.
int parser_process_main(int argc, char** argv);

/// Mode handlers run inside the helper; each writes its result to `out_fd` and returns 0 on
/// success or a positive exit code. `input_fd` is the helper's standard input.
int soup_parser_child(const std::vector<std::string>& arguments, int input_fd, int out_fd);
int octomap_parser_child(const std::string& mode, const std::vector<std::string>& arguments, int input_fd,
                         int out_fd);

/// False when the build runs under a sanitizer that reserves huge address ranges (ASan, MSan,
/// TSan): the helper then applies no RLIMIT_AS, only the CPU limit.
bool address_space_limit_enforced();

/// Bounded, EINTR-safe reads / writes of exactly n bytes; false on EOF or error.
bool read_exact(int fd, void* data, std::size_t n);
bool write_exact(int fd, const void* data, std::size_t n);

}  // namespace detail
}  // namespace medial_grasp
