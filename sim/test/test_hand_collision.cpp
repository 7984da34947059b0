// HandCollision's local triangle lists (the closing's exact queries) against FCL's tree search.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "hand_collision.hpp"
#include "medial_grasp/sim/hand_model.hpp"
#include "test_shapes.hpp"

namespace medial_grasp {
namespace {

const std::string kModels = MEDIAL_GRASP_MODELS_SOURCE_DIR;

/// A rotation from a normalised random quaternion (not uniform on SO(3); enough to vary poses).
Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  return Eigen::Quaterniond(Eigen::Vector4d(unit(rng), unit(rng), unit(rng), unit(rng)).normalized())
      .toRotationMatrix();
}

class HandCollisionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const Status s = HandModel::load(kModels + "/armar3_hand.hand.json", &hand_);
    ASSERT_TRUE(s.ok()) << s.to_string();
  }
  HandModel hand_;
};

// Random poses of every link within 2 cm of a 64-segment cylinder: the distance over the triangles
// gathered around the pose equals the tree search's exact distance, and "nothing below the cutoff"
// agrees.
TEST_F(HandCollisionTest, LocalTrianglesMatchTreeSearchNearACylinder) {
  const TriangleMesh mesh = test::cylinder_mesh(0.04, 0.12);
  GraspObject object(mesh, Eigen::Vector3d(0.0, 0.0, 0.06), 0.07, "cylinder");
  HandCollision collision(hand_, object);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double cutoff = 0.01;
  int compared = 0, beyond = 0;
  for (int link = 0; link < static_cast<int>(hand_.links().size()); ++link) {
    if (!collision.has_shapes(link)) continue;
    for (int k = 0; k < 60; ++k) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = random_rotation(rng);
      const double angle = 3.14159 * unit(rng);
      const double radius = 0.04 + collision.sphere_radius(link) * (0.3 + 0.7 * (0.5 + 0.5 * unit(rng)));
      X.translation() = Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), 0.06 + 0.05 * unit(rng)) -
                        X.linear() * collision.sphere_center_L(link);
      const LinkProximity tree = collision.link_object(link, X, cutoff);
      if (collision.coarse_bound(link, X) > 0.005) continue;  // the tree search is exact only near
      LocalTriangles local;
      collision.gather_triangles(link, X, cutoff + 0.005, &local);
      const LinkProximity list = collision.link_triangles(link, X, local.faces, cutoff);
      if (tree.exact && tree.distance < cutoff) {
        ASSERT_TRUE(list.exact) << "link " << link << " pose " << k;
        EXPECT_NEAR(list.distance, tree.distance, 1e-7) << "link " << link << " pose " << k;
        ++compared;
      } else {
        EXPECT_FALSE(list.exact && list.distance < cutoff - 1e-7) << "link " << link << " pose " << k;
        ++beyond;
      }
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(beyond, 10);
}

// The gathered list holds every triangle within its radius of the link, wherever the link is: on a
// flat sphere cap (a grid one cell thick), beside it, and far outside the grid's box (clamped cells).
TEST_F(HandCollisionTest, GatheredListHoldsEveryTriangleWithinItsRadius) {
  TriangleMesh mesh = test::sphere_mesh(0.06, Eigen::Vector3d::Zero(), 12, 24);
  for (auto& v : mesh.vertices) v.z() *= 0.1;  // 12 cm x 12 cm x 1.2 cm
  GraspObject object(mesh, Eigen::Vector3d::Zero(), 0.06, "lens");
  HandCollision collision(hand_, object);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double radius = 0.015;
  int inside = 0;
  for (int link = 0; link < static_cast<int>(hand_.links().size()); ++link) {
    if (!collision.has_shapes(link)) continue;
    for (int k = 0; k < 12; ++k) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = random_rotation(rng);
      const double spread = k < 10 ? 0.08 : 0.5;
      X.translation() = spread * Eigen::Vector3d(unit(rng), unit(rng), 0.3 * unit(rng)) -
                        X.linear() * collision.sphere_center_L(link);
      LocalTriangles local;
      collision.gather_triangles(link, X, radius, &local);
      std::vector<char> listed(mesh.faces.size(), 0);
      for (int f : local.faces) listed[static_cast<std::size_t>(f)] = 1;
      for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
        const LinkProximity p = collision.link_triangles(link, X, {f}, 1.0);
        if (p.distance > radius) continue;
        ++inside;
        EXPECT_TRUE(listed[static_cast<std::size_t>(f)]) << "link " << link << " pose " << k << " face " << f
                                                          << " at " << p.distance;
      }
    }
  }
  EXPECT_GT(inside, 200);
}

// A list gathered with a small radius misses far triangles: the query reports only what it has
// (the executor rebuilds the list when the link has moved further than radius - cutoff).
TEST_F(HandCollisionTest, EmptyListFindsNothing) {
  const TriangleMesh mesh = test::box_mesh(Eigen::Vector3d(-0.05, -0.05, 0.0), Eigen::Vector3d(0.05, 0.05, 0.1));
  GraspObject object(mesh, Eigen::Vector3d(0.0, 0.0, 0.05), 0.09, "box");
  HandCollision collision(hand_, object);
  const int link = hand_.link_index("index_link1");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, 0.0, 0.1 + 0.003 + collision.sphere_radius(link)) -
                    collision.sphere_center_L(link);
  LocalTriangles local;
  collision.gather_triangles(link, X, 0.02, &local);
  ASSERT_FALSE(local.faces.empty());
  const LinkProximity full = collision.link_triangles(link, X, local.faces, 0.05);
  const LinkProximity tree = collision.link_object(link, X, 0.05);
  ASSERT_TRUE(full.exact);
  EXPECT_NEAR(full.distance, tree.distance, 1e-7);
  const LinkProximity none = collision.link_triangles(link, X, {}, 0.05);
  EXPECT_FALSE(none.exact);
  EXPECT_DOUBLE_EQ(none.distance, 0.05);
}

// A patch corner on or just inside the surface (FCL reports a collision and leaves its nearest
// points unset): the nearest object point is the query point itself, not uninitialised memory
// (seen as contacts at (6.95e-310, -0.189, 6.95e-310) on the salad bowl and the detergent).
TEST_F(HandCollisionTest, PointOnOrInsideTheSurfaceIsItsOwnNearestPoint) {
  const TriangleMesh mesh = test::box_mesh(Eigen::Vector3d(-0.02, -0.03, 0.0), Eigen::Vector3d(0.02, 0.03, 0.06));
  GraspObject object(mesh, Eigen::Vector3d(0.0, 0.0, 0.03), 0.05, "box");
  HandCollision collision(hand_, object);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.02, 0.001, 0.03), Eigen::Vector3d(0.02 - 1e-10, 0.001, 0.03),
                                   Eigen::Vector3d(0.0199995, 0.001, 0.03)}) {
    const LinkProximity q = collision.point_object(p, 0.001);
    ASSERT_TRUE(q.exact);
    EXPECT_LE(q.distance, 1e-6);
    EXPECT_LT((q.p_object_O - p).norm(), 1e-6) << q.p_object_O.transpose() << " d " << q.distance << " face " << q.face;
  }
}

}  // namespace
}  // namespace medial_grasp
