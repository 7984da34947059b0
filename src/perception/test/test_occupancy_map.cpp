#include "medial_grasp/perception/occupancy_map.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "medial_grasp/perception/mesh_query.hpp"

namespace medial_grasp {
namespace {

namespace fs = std::filesystem;

// Largest per-axis offset from p to the nearest surface point: "within one voxel" means at most
// one voxel size along each axis (a sample at a box edge can be off along two axes).
double voxel_offset(const MeshQuery& q, const Eigen::Vector3d& p) {
  return (q.closest_point(p) - p).cwiseAbs().maxCoeff();
}

TriangleMesh box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  }
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// Box with faces off the voxel grid, so every face is quantised.
const TriangleMesh& test_box() {
  static const TriangleMesh m = box(Eigen::Vector3d(-0.0512, -0.0413, 0.0011), Eigen::Vector3d(0.0488, 0.0391, 0.0617));
  return m;
}

class OccupancyMapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mg_octo_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(OccupancyMapTest, ScanSaveLoadSampleWithinOneVoxelOfTheMesh) {
  DepthScanOptions scan;
  scan.octree_resolution = 0.005;
  std::size_t points = 0;
  const OccupancyMap scanned = simulate_depth_scan(test_box(), scan, &points);
  ASSERT_TRUE(scanned.valid());
  EXPECT_GT(points, 10000u);
  ASSERT_TRUE(scanned.save(path("box.bt")).ok());
  OccupancyMap map;
  const Status s = OccupancyMap::load(path("box.bt"), &map);
  ASSERT_TRUE(s.ok()) << s.to_string();
  EXPECT_DOUBLE_EQ(map.resolution(), 0.005);
  EXPECT_EQ(map.occupied_leaf_count(), scanned.occupied_leaf_count());

  const double voxel = map.resolution();
  SamplingOptions opt;
  opt.resolution = 0.01;
  const SurfaceSamples from_map = sample_occupancy(map, opt);
  const SurfaceSamples from_mesh = sample_surface(test_box(), opt);
  const MeshQuery q(test_box());
  ASSERT_GT(from_map.size(), 100u);
  for (std::size_t i = 0; i < from_map.size(); ++i) {
    ASSERT_LE(voxel_offset(q, from_map.points[i]), voxel + 1e-6) << from_map.points[i].transpose();
  }
  // Normals: the face normal of the box face next to the sample.
  int agree = 0;
  for (std::size_t i = 0; i < from_map.size(); ++i) {
    int face = -1;
    q.closest_point(from_map.points[i], &face);
    const Eigen::Vector3d& a = test_box().vertices[test_box().faces[face][0]];
    const Eigen::Vector3d& b = test_box().vertices[test_box().faces[face][1]];
    const Eigen::Vector3d& c = test_box().vertices[test_box().faces[face][2]];
    if (from_map.normals[i].dot((b - a).cross(c - a).normalized()) > 0.99) ++agree;
  }
  // Ray lines inside the outermost voxel layer (the occupied box is up to one voxel larger than the
  // mesh's per side) run along a face and add entry/exit samples at its edges with the normal of
  // the neighbouring face: about a fifth of the samples here, all within one voxel of the surface.
  EXPECT_GT(agree, 0.75 * from_map.size());
  // Comparable sampling density (the extra outer-layer lines add up to ~30 %); every mesh sample
  // has a map sample near it.
  EXPECT_GT(from_map.size(), 0.9 * from_mesh.size());
  EXPECT_LT(from_map.size(), 1.4 * from_mesh.size());
  int covered = 0;
  for (const auto& p : from_mesh.points) {
    for (const auto& m : from_map.points) {
      if ((p - m).norm() < opt.resolution + voxel) {
        ++covered;
        break;
      }
    }
  }
  EXPECT_GT(covered, 0.95 * from_mesh.size());
  EXPECT_LT((from_map.center_of_mass - Eigen::Vector3d(-0.0012, -0.0011, 0.0314)).norm(), 2 * voxel);
}

TEST_F(OccupancyMapTest, PrunedLeavesOfAFilledMapSampleLikeFineOnes) {
  DepthScanOptions scan;
  scan.octree_resolution = 0.005;
  scan.fill_interior = true;
  const OccupancyMap map = simulate_depth_scan(test_box(), scan);
  // The filled interior prunes into leaves larger than the resolution.
  EXPECT_LT(map.occupied_leaf_count(), map.occupied_voxel_centers().size());
  SamplingOptions opt;
  const SurfaceSamples s = sample_occupancy(map, opt);
  const MeshQuery q(test_box());
  for (std::size_t i = 0; i < s.size(); ++i) ASSERT_LE(voxel_offset(q, s.points[i]), map.resolution() + 1e-6);
  EXPECT_EQ(s.center_of_mass_kind, CenterOfMassKind::kSolid);
  EXPECT_LT((s.center_of_mass - Eigen::Vector3d(-0.0012, -0.0011, 0.0314)).norm(), map.resolution());
  opt.all_crossings = false;  // castRay, first hits only
  const SurfaceSamples first = sample_occupancy(map, opt);
  EXPECT_GT(first.size(), 0.8 * s.size());
  for (std::size_t i = 0; i < first.size(); ++i) ASSERT_LE(voxel_offset(q, first.points[i]), map.resolution() + 1e-6);
}

TEST_F(OccupancyMapTest, PartialViewSeesLess) {
  DepthScanOptions full, partial;
  partial.num_views = 1;
  const OccupancyMap a = simulate_depth_scan(test_box(), full);
  const OccupancyMap b = simulate_depth_scan(test_box(), partial);
  EXPECT_LT(b.occupied_leaf_count(), a.occupied_leaf_count() / 2);
  Eigen::Vector3d lo, hi;
  ASSERT_TRUE(b.occupied_bbox(&lo, &hi));
  EXPECT_LT(hi.x() - lo.x(), 0.02);  // only the +x face is seen from +x
}

TEST_F(OccupancyMapTest, UnseenCellsOfAScanAllAroundFillTheSolid) {
  DepthScanOptions scan;
  scan.octree_resolution = 0.005;
  OccupancyMap scanned = simulate_depth_scan(test_box(), scan);
  EXPECT_FALSE(scanned.is_occupied(Eigen::Vector3d(0.0, 0.0, 0.03)));  // the inside is never seen
  EXPECT_GT(mark_unseen_occupied(&scanned), 0u);
  EXPECT_TRUE(scanned.is_occupied(Eigen::Vector3d(0.0, 0.0, 0.03)));
  scan.fill_interior = true;  // the mesh's own inside test
  const OccupancyMap filled = simulate_depth_scan(test_box(), scan);
  const double a = static_cast<double>(scanned.occupied_voxel_centers().size());
  const double b = static_cast<double>(filled.occupied_voxel_centers().size());
  EXPECT_NEAR(a / b, 1.0, 0.05) << a << " vs " << b;
}

TEST_F(OccupancyMapTest, UnseenCellsNeverFillSpaceTheViewsSawThrough) {
  // A U: two walls 5 cm apart on a base plate. Rays that return from the plate or the inner walls
  // cross the gap, so it is seen free (a ray that returns nothing carves nothing).
  TriangleMesh u = box(Eigen::Vector3d(-0.0512, -0.0413, 0.0011), Eigen::Vector3d(0.0588, 0.0391, 0.0111));
  for (const TriangleMesh& wall : {box(Eigen::Vector3d(-0.0512, -0.0413, 0.0111), Eigen::Vector3d(-0.0212, 0.0391, 0.0617)),
                                   box(Eigen::Vector3d(0.0288, -0.0413, 0.0111), Eigen::Vector3d(0.0588, 0.0391, 0.0617))}) {
    const int offset = static_cast<int>(u.vertices.size());
    u.vertices.insert(u.vertices.end(), wall.vertices.begin(), wall.vertices.end());
    for (auto f : wall.faces) u.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  }
  DepthScanOptions scan;
  scan.octree_resolution = 0.005;
  OccupancyMap map = simulate_depth_scan(u, scan);
  mark_unseen_occupied(&map);
  EXPECT_FALSE(map.is_occupied(Eigen::Vector3d(0.0038, -0.0011, 0.0364)));  // middle of the gap
  EXPECT_TRUE(map.is_occupied(Eigen::Vector3d(-0.0362, -0.0011, 0.0314)));  // inside the left slab
  EXPECT_TRUE(map.is_occupied(Eigen::Vector3d(0.0438, -0.0011, 0.0314)));   // inside the right slab
}

TEST_F(OccupancyMapTest, UnseenCellsOfOneViewStayInsideTheBoxItSaw) {
  DepthScanOptions scan;
  scan.num_views = 1;  // from +x: only the +x face is seen
  OccupancyMap map = simulate_depth_scan(test_box(), scan);
  Eigen::Vector3d lo0, hi0, lo, hi;
  ASSERT_TRUE(map.occupied_bbox(&lo0, &hi0));
  mark_unseen_occupied(&map);
  ASSERT_TRUE(map.occupied_bbox(&lo, &hi));
  EXPECT_LT((lo - lo0).norm() + (hi - hi0).norm(), 1e-9);
  EXPECT_FALSE(map.is_occupied(Eigen::Vector3d(0.0, 0.0, 0.03)));  // beyond what the view saw
}

TEST_F(OccupancyMapTest, MarkingUnseenCellsRefusesAnEmptyMap) {
  EXPECT_THROW(mark_unseen_occupied(nullptr), std::invalid_argument);
  OccupancyMap empty;
  EXPECT_THROW(mark_unseen_occupied(&empty), std::invalid_argument);
}

TEST_F(OccupancyMapTest, NoiseIsSeeded) {
  DepthScanOptions scan;
  scan.num_views = 2;
  scan.camera.range_noise_stddev = 0.002;
  const OccupancyMap a = simulate_depth_scan(test_box(), scan);
  const OccupancyMap b = simulate_depth_scan(test_box(), scan);
  EXPECT_EQ(a.occupied_voxel_centers(), b.occupied_voxel_centers());
  scan.camera.seed = 99;
  const OccupancyMap c = simulate_depth_scan(test_box(), scan);
  EXPECT_NE(a.occupied_voxel_centers(), c.occupied_voxel_centers());
}

TEST_F(OccupancyMapTest, BadFilesGiveStatuses) {
  OccupancyMap map;
  auto expect_error = [&](const std::string& p, const std::string& what) {
    const Status s = OccupancyMap::load(p, &map);
    EXPECT_FALSE(s.ok()) << p;
    EXPECT_NE(s.message().find(p), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(what), std::string::npos) << "expected '" << what << "' in: " << s.message();
  };
  expect_error(path("missing.bt"), "no such file");
  fs::create_directories(path("dir.bt"));
  expect_error(path("dir.bt"), "is a directory");
  std::ofstream(path("empty.bt")).close();
  expect_error(path("empty.bt"), "empty file");
  std::ofstream(path("map.xyz")) << "# Octomap OcTree binary file\n";
  expect_error(path("map.xyz"), "unknown OctoMap extension");
  std::ofstream(path("garbage.bt")) << "hello world\n\x01\x02\x03";
  expect_error(path("garbage.bt"), "not an OctoMap file");
  std::ofstream(path("lying.bt")) << "# Octomap OcTree binary file\nid OcTree\nsize 99999999\nres 0.01\ndata\n";
  expect_error(path("lying.bt"), "lying.bt");
  std::ofstream(path("wrong.ot")) << "# Octomap OcTree file\nid ColorOcTree\nsize 1\nres 0.01\ndata\n";
  expect_error(path("wrong.ot"), "wrong.ot");
  // A real map cut short.
  ASSERT_TRUE(simulate_depth_scan(test_box()).save(path("full.bt")).ok());
  std::ifstream in(path("full.bt"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(path("cut.bt"), std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  expect_error(path("cut.bt"), "cut.bt");
}

TEST_F(OccupancyMapTest, OtRoundTrip) {
  const OccupancyMap a = simulate_depth_scan(test_box());
  ASSERT_TRUE(a.save(path("box.ot")).ok());
  OccupancyMap b;
  ASSERT_TRUE(OccupancyMap::load(path("box.ot"), &b).ok());
  EXPECT_EQ(a.occupied_voxel_centers(), b.occupied_voxel_centers());
}

TEST_F(OccupancyMapTest, BlobsAsOctomapServerPublishesThemGiveTheFilesMap) {
  // A .bt read back from its binary message stream and an .ot from its full stream hold the same
  // tree as the file: the same voxels and the same samples.
  const OccupancyMap scanned = simulate_depth_scan(test_box());
  for (const bool binary : {true, false}) {
    const std::string file = path(binary ? "box.bt" : "box.ot");
    ASSERT_TRUE(scanned.save(file).ok());
    OccupancyMap from_file;
    ASSERT_TRUE(OccupancyMap::load(file, &from_file).ok());
    OctomapBlob blob;
    ASSERT_TRUE(from_file.to_blob(binary, &blob).ok());
    EXPECT_EQ(blob.binary, binary);
    EXPECT_EQ(blob.id, "OcTree");
    EXPECT_EQ(blob.resolution, from_file.resolution());
    OccupancyMap from_blob;
    const Status s = OccupancyMap::from_blob(blob, "box", &from_blob);
    ASSERT_TRUE(s.ok()) << s.to_string();
    EXPECT_EQ(from_blob.resolution(), from_file.resolution());
    EXPECT_EQ(from_blob.occupied_voxel_centers(), from_file.occupied_voxel_centers()) << file;
    const SurfaceSamples a = sample_occupancy(from_file);
    const SurfaceSamples b = sample_occupancy(from_blob);
    EXPECT_EQ(a.points, b.points) << file;
    EXPECT_EQ(a.normals, b.normals) << file;
  }
}

TEST_F(OccupancyMapTest, HostileBlobsGiveStatusesNamingTheMap) {
  OctomapBlob good;
  ASSERT_TRUE(simulate_depth_scan(test_box()).to_blob(true, &good).ok());
  auto expect_error = [](const OctomapBlob& blob, const std::string& what) {
    OccupancyMap map;
    const Status s = OccupancyMap::from_blob(blob, "hostile", &map);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << s.to_string();
    EXPECT_NE(s.message().find("hostile"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(what), std::string::npos) << "expected '" << what << "' in: " << s.message();
    EXPECT_FALSE(map.valid());
  };
  OctomapBlob b = good;
  b.data.clear();
  expect_error(b, "no node data");
  b = good;
  b.data.assign(kMaxOctomapBlobBytes + 1, '\x55');
  expect_error(b, "64 MiB");
  b = good;
  b.resolution = std::nan("");
  expect_error(b, "resolution");
  b.resolution = 0.0;
  expect_error(b, "resolution");
  b = good;
  b.id = "ColorOcTree";
  b.binary = false;
  expect_error(b, "not supported");
  b = good;
  b.id = "SomethingElse";
  expect_error(b, "not supported");
  b = good;
  b.data += "trailing";
  expect_error(b, "bytes left");
  // Cut short, and random bytes: octomap's reader runs in a child process, so whatever it does
  // (reading past the end, deep recursion) ends as a status.
  b = good;
  b.data.resize(b.data.size() / 3);
  OccupancyMap map;
  Status s = OccupancyMap::from_blob(b, "cut", &map);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("cut"), std::string::npos) << s.message();
  b.data.assign(4096, '\xff');
  s = OccupancyMap::from_blob(b, "ones", &map);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("ones"), std::string::npos) << s.message();
  EXPECT_FALSE(map.valid());
}

TEST(OccupancyMapOptions, BadOptionsThrow) {
  DepthScanOptions scan;
  scan.num_views = 0;
  EXPECT_THROW(simulate_depth_scan(test_box(), scan), std::invalid_argument);
  EXPECT_THROW(simulate_depth_scan(TriangleMesh{}), std::invalid_argument);
  EXPECT_THROW(sample_occupancy(OccupancyMap{}), std::invalid_argument);
}

}  // namespace
}  // namespace medial_grasp
