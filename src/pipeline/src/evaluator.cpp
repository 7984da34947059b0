#include "evaluator.hpp"

#include <stdexcept>
#include <vector>

#include "medial_grasp/sim/grasp_executor.hpp"
#include "medial_grasp/sim/grasp_object.hpp"

namespace medial_grasp {
namespace detail {
namespace {

PoseRecord pose_record(const Eigen::Isometry3d& X) {
  PoseRecord p;
  p.position = X.translation();
  p.rotation = Eigen::Quaterniond(X.rotation()).normalized();
  // One sign for equal rotations, so that files compare equal.
  if (p.rotation.w() < 0.0) p.rotation.coeffs() *= -1.0;
  return p;
}

class SimEvaluator final : public CandidateEvaluator {
 public:
  SimEvaluator(const HandModel& hand, const TriangleMesh& mesh, const ObjectInfo& info, const PlanOptions& options,
               int workers)
      : hand_(hand), object_(mesh, info.center_of_mass, info.max_radius, info.name) {
    ExecutorOptions eo;
    eo.quality.friction = options.friction;
    eo.quality.cone_edges = options.cone_edges;
    eo.convention = options.approach_axis;
    eo.support_normal = Eigen::Vector3d::UnitZ();
    eo.support_offset = info.bbox_min.z();  // The object stands on its support plane.
    eo.support_obstacle = options.support_obstacle;
    eo.support_lift = options.support_lift;
    eo.robust.samples = options.robust_samples;
    eo.robust.friction_mean = options.friction;
    eo.robust.seed = options.seed;
    for (int w = 0; w < workers; ++w) executors_.push_back(std::make_unique<GraspExecutor>(hand_, object_, eo));
  }

  GraspRecord evaluate(const GraspCandidate& candidate, int worker) override {
    const GraspResult res = executor(worker).execute(candidate);
    GraspRecord g;
    set_candidate_fields(res.candidate, hand_.spec(), &g);  // the target as executed (raised on a table)
    g.hand_pose = pose_record(res.X_OH);
    g.pregrasp_pose = pose_record(res.X_OH_pregrasp);
    for (std::size_t j = 0; j < res.joint_names.size() && j < res.final_joints.size(); ++j) {
      g.joints[res.joint_names[j]] = res.final_joints[j];
    }
    g.touches_support = res.touches_support;
    for (const Contact& c : res.contacts) g.contacts.push_back({c.position, c.normal.normalized(), c.link});
    g.force_closure = res.quality.force_closure;
    g.epsilon = res.quality.epsilon;
    g.epsilon_linf = res.quality.epsilon_linf;
    g.volume = res.quality.volume;
    return g;
  }

  RobustRecord robust(const GraspCandidate& candidate, int worker) override {
    const RobustQuality q = executor(worker).robust_quality(candidate);
    return RobustRecord{q.fc_rate, q.epsilon_mean};
  }

 private:
  GraspExecutor& executor(int worker) {
    if (worker < 0 || worker >= static_cast<int>(executors_.size())) {
      throw std::invalid_argument("evaluator: worker " + std::to_string(worker) + " out of range");
    }
    return *executors_[worker];
  }

  const HandModel& hand_;
  GraspObject object_;
  std::vector<std::unique_ptr<GraspExecutor>> executors_;
};

}  // namespace

void set_candidate_fields(const GraspCandidate& candidate, const HandSpec& hand, GraspRecord* g) {
  g->heuristic = heuristic_name(candidate.heuristic);
  g->approach = candidate.approach_O.normalized();
  g->target = candidate.target_O;
  g->roll = candidate.roll;
  g->preshape = candidate.preshape.empty() ? hand.default_preshape : candidate.preshape;
  g->d_back = candidate.d_back;
}

Status make_evaluator(const HandModel& hand, const TriangleMesh& mesh, const ObjectInfo& info,
                      const PlanOptions& options, int workers, std::unique_ptr<CandidateEvaluator>* out) {
  try {
    *out = std::make_unique<SimEvaluator>(hand, mesh, info, options, std::max(1, workers));
  } catch (const std::invalid_argument& e) {
    return Status(StatusCode::kInvalidInput, std::string("grasp simulation: ") + e.what());
  }
  return Status();
}

}  // namespace detail
}  // namespace medial_grasp
