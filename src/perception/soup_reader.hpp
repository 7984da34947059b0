#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "medial_grasp/interfaces/status.hpp"
#include "parser_process.hpp"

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
/// polygon-soup I/O, in the parser helper process (run_isolated()) under RLIMIT_AS / RLIMIT_CPU
/// when limits.isolate. Sets `format` to "obj", "stl", "ply" or "off" and `file_bytes`. Never
/// throws.
Status read_polygon_soup_file(const std::string& path, const SoupLimits& limits,
                              std::vector<Eigen::Vector3d>* points,
                              std::vector<std::vector<std::size_t>>* polygons, std::string* format,
                              std::size_t* file_bytes);

}  // namespace detail
}  // namespace medial_grasp
