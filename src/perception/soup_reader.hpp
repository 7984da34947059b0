#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "medial_grasp/interfaces/status.hpp"

namespace medial_grasp {
namespace detail {

/// Limits applied while reading an untrusted polygon soup.
struct SoupLimits {
  std::size_t max_vertices = 0;
  std::size_t max_faces = 0;
  std::size_t max_file_bytes = 0;
  bool isolate = true;
  std::size_t child_memory_bytes = 0;
  unsigned child_cpu_seconds = 60;
};

/// Checks a mesh file before parsing (exists, regular, non-empty, size, extension, and for STL /
/// PLY / OFF the element counts of the header against the file size; then the body of OBJ, ASCII
/// STL, ASCII OFF and PLY files value by value, so that a bad file gets a message naming the line
/// or element and the problem instead of CGAL's generic refusal), then reads it with CGAL's
/// polygon-soup I/O, in a child process under RLIMIT_AS / RLIMIT_CPU when limits.isolate. Sets
/// `format` to "obj", "stl", "ply" or "off" and `file_bytes`. Never throws.
Status read_polygon_soup_file(const std::string& path, const SoupLimits& limits,
                              std::vector<Eigen::Vector3d>* points,
                              std::vector<std::vector<std::size_t>>* polygons, std::string* format,
                              std::size_t* file_bytes);

/// Runs `work` in a forked child under the address-space and CPU limits (`memory_bytes` is the
/// budget above the address space the process maps at the fork; 0: no limit); `work` writes its result
/// to the file descriptor it is given and returns 0 on success, or a positive code whose meaning the
/// caller knows. `read_result` is called in the parent with the read end of the pipe and must read
/// with bounded sizes. The returned status names `path` and explains crashes and limits.
Status run_isolated(const std::string& path, std::size_t memory_bytes, unsigned cpu_seconds,
                    int (*work)(int fd, void* ctx), void* work_ctx,
                    Status (*read_result)(int fd, void* ctx), void* read_ctx);

/// False when the build runs under a sanitizer that reserves huge address ranges (ASan, MSan,
/// TSan): run_isolated() then applies no RLIMIT_AS, only the CPU limit.
bool address_space_limit_enforced();

/// Bounded, EINTR-safe reads / writes of exactly n bytes; false on EOF or error.
bool read_exact(int fd, void* data, std::size_t n);
bool write_exact(int fd, const void* data, std::size_t n);

}  // namespace detail
}  // namespace medial_grasp
