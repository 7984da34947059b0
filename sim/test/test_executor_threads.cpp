// The evaluator pool's threading contract (src/pipeline/src/evaluator.cpp, paper §III): one
// GraspExecutor per worker thread, every worker sharing one HandModel and one GraspObject, both
// documented immutable and shareable. Three workers evaluating candidates at once give exactly the
// sequential results. scripts/tsan runs this under ThreadSanitizer, which reports any unsynchronised
// write to the shared hand or object (lazy caches, shared Simbody or FCL state); the workers take
// fixed shares of the candidates, so no atomic hand-off orders their accesses for TSan.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "medial_grasp/sim/grasp_executor.hpp"
#include "test_shapes.hpp"

namespace medial_grasp {
namespace {

const std::string kModels = MEDIAL_GRASP_MODELS_SOURCE_DIR;
constexpr int kWorkers = 3;

// Side grasps around a 6 cm cylinder: approach directions every 40 degrees, alternating roll,
// preshape and back-off, some aimed high enough to touch only the top.
std::vector<GraspCandidate> candidates() {
  std::vector<GraspCandidate> out;
  for (int k = 0; k < 9; ++k) {
    const double a = k * 2.0 * M_PI / 9.0;
    GraspCandidate c;
    c.id = static_cast<std::uint32_t>(k);
    c.approach_O = Eigen::Vector3d(-std::cos(a), -std::sin(a), k % 3 == 2 ? -0.3 : 0.0);
    c.target_O = Eigen::Vector3d(0.0, 0.0, k % 3 == 2 ? 0.14 : 0.075);
    c.roll = k % 2 == 0 ? M_PI / 2 : 0.0;
    c.preshape = k % 2 == 0 ? "power" : "";
    c.d_back = k % 4 == 3 ? 0.02 : 0.0;
    out.push_back(c);
  }
  return out;
}

void expect_same(const GraspResult& a, const GraspResult& b, std::size_t i) {
  SCOPED_TRACE("candidate " + std::to_string(i));
  EXPECT_EQ(a.approach_contact, b.approach_contact);
  EXPECT_EQ(a.X_OH.matrix(), b.X_OH.matrix());
  EXPECT_EQ(a.final_joints, b.final_joints);
  EXPECT_EQ(a.touches_support, b.touches_support);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t c = 0; c < a.contacts.size(); ++c) {
    EXPECT_EQ(a.contacts[c].position, b.contacts[c].position);
    EXPECT_EQ(a.contacts[c].link, b.contacts[c].link);
  }
  EXPECT_EQ(a.quality.force_closure, b.quality.force_closure);
  EXPECT_EQ(a.quality.epsilon, b.quality.epsilon);
}

TEST(ExecutorThreads, ThreeWorkersSharingOneHandAndObjectMatchTheSequentialResults) {
  HandModel hand;
  const Status s = HandModel::load(kModels + "/armar3_hand.hand.json", &hand);
  ASSERT_TRUE(s.ok()) << s.to_string();
  const TriangleMesh mesh = test::cylinder_mesh(0.03, 0.15, 0.0, 32);
  const GraspObject object(mesh, Eigen::Vector3d(0, 0, 0.075), 0.0822, "cylinder");
  const std::vector<GraspCandidate> cands = candidates();

  std::vector<GraspResult> sequential;
  {
    GraspExecutor executor(hand, object);
    for (const GraspCandidate& c : cands) sequential.push_back(executor.execute(c));
  }

  // As SimEvaluator does: the executors are built first, then used concurrently, one per worker.
  std::vector<std::unique_ptr<GraspExecutor>> executors;
  for (int w = 0; w < kWorkers; ++w) executors.push_back(std::make_unique<GraspExecutor>(hand, object));
  std::vector<GraspResult> parallel(cands.size());
  std::vector<std::thread> threads;
  for (int w = 0; w < kWorkers; ++w) {
    threads.emplace_back([&, w] {
      for (std::size_t i = static_cast<std::size_t>(w); i < cands.size(); i += kWorkers) {
        parallel[i] = executors[w]->execute(cands[i]);
      }
    });
  }
  for (auto& t : threads) t.join();

  std::size_t touched = 0;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    expect_same(sequential[i], parallel[i], i);
    touched += sequential[i].contacts.empty() ? 0 : 1;
  }
  // The set is not trivial: most grasps reach the cylinder.
  EXPECT_GE(touched, cands.size() / 2);
}

}  // namespace
}  // namespace medial_grasp
