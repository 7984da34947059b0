#pragma once

#include <vector>

#include <Eigen/Core>

namespace medial_grasp {
namespace detail {

/// Boundary surface of a set of occupied cubic voxels of edge `voxel` [m] centred at `centers`:
/// one quad (as two triangles, outward winding) per face between an occupied and a free voxel.
/// Shared corners are one vertex. Used to give OctoMap input a mesh for collision and drawing.
void voxel_boundary_soup(const std::vector<Eigen::Vector3d>& centers, double voxel,
                         std::vector<Eigen::Vector3d>* points, std::vector<std::vector<std::size_t>>* polygons);

/// Taubin's lambda|mu smoothing (G. Taubin, "A signal processing approach to fair surface design",
/// SIGGRAPH 1995) of a polygon mesh's vertices: `passes` pairs of uniform-Laplacian steps with
/// lambda = 0.33 (shrinking) and mu = -0.34 (inflating), which low-pass filter the surface without
/// the shrinkage of plain Laplacian smoothing. A voxel staircase becomes a surface within about a
/// voxel of the original with normals that vary smoothly. Throws std::invalid_argument for
/// negative `passes` or a polygon index out of range.
void taubin_smooth(const std::vector<std::vector<std::size_t>>& polygons, int passes,
                   std::vector<Eigen::Vector3d>* points);

}  // namespace detail
}  // namespace medial_grasp
