#include "voxel_mesh.hpp"

#include <array>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

namespace medial_grasp {
namespace detail {

void voxel_boundary_soup(const std::vector<Eigen::Vector3d>& centers, double voxel,
                         std::vector<Eigen::Vector3d>* points, std::vector<std::vector<std::size_t>>* polygons) {
  if (!(voxel > 0.0) || !std::isfinite(voxel)) {
    throw std::invalid_argument("voxel_boundary_soup: voxel size " + std::to_string(voxel));
  }
  using Key = std::array<long long, 3>;
  std::set<Key> occupied;
  for (const auto& c : centers) {
    occupied.insert({std::llround(std::floor(c.x() / voxel)), std::llround(std::floor(c.y() / voxel)),
                     std::llround(std::floor(c.z() / voxel))});
  }
  std::map<Key, std::size_t> corner_index;
  auto corner = [&](const Key& k) {
    auto it = corner_index.find(k);
    if (it != corner_index.end()) return it->second;
    const std::size_t i = points->size();
    points->emplace_back(voxel * static_cast<double>(k[0]), voxel * static_cast<double>(k[1]),
                         voxel * static_cast<double>(k[2]));
    corner_index.emplace(k, i);
    return i;
  };
  points->clear();
  polygons->clear();
  for (const Key& v : occupied) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int side = 0; side < 2; ++side) {
        Key n = v;
        n[axis] += side ? 1 : -1;
        if (occupied.count(n)) continue;
        // Face in the plane axis = v[axis] + side; corners counter-clockwise seen from outside.
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        std::array<Key, 4> quad;
        const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
        for (int i = 0; i < 4; ++i) {
          Key k = v;
          k[axis] += side;
          k[a] += du[i];
          k[b] += dv[i];
          quad[i] = k;
        }
        std::vector<std::size_t> ids;
        for (int i = 0; i < 4; ++i) ids.push_back(corner(quad[i]));
        // (a, b, axis) is right-handed, so this order faces +axis; flip for the -axis side.
        if (!side) std::swap(ids[1], ids[3]);
        polygons->push_back({ids[0], ids[1], ids[2]});
        polygons->push_back({ids[0], ids[2], ids[3]});
      }
    }
  }
}

void taubin_smooth(const std::vector<std::vector<std::size_t>>& polygons, int passes,
                   std::vector<Eigen::Vector3d>* points) {
  if (passes < 0) throw std::invalid_argument("taubin_smooth: passes " + std::to_string(passes));
  if (passes == 0) return;
  constexpr double kLambda = 0.33, kMu = -0.34;
  for (const auto& f : polygons) {
    for (std::size_t v : f) {
      if (v >= points->size()) throw std::invalid_argument("taubin_smooth: vertex index " + std::to_string(v));
    }
  }
  std::vector<std::set<std::size_t>> neighbours(points->size());
  for (const auto& f : polygons) {
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::size_t a = f[i], b = f[(i + 1) % f.size()];
      neighbours[a].insert(b);
      neighbours[b].insert(a);
    }
  }
  std::vector<Eigen::Vector3d> next(points->size());
  auto step = [&](double factor) {
    for (std::size_t i = 0; i < points->size(); ++i) {
      if (neighbours[i].empty()) {
        next[i] = (*points)[i];
        continue;
      }
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t j : neighbours[i]) mean += (*points)[j];
      mean /= static_cast<double>(neighbours[i].size());
      next[i] = (*points)[i] + factor * (mean - (*points)[i]);
    }
    points->swap(next);
  };
  for (int k = 0; k < passes; ++k) {
    step(kLambda);
    step(kMu);
  }
}

}  // namespace detail
}  // namespace medial_grasp
