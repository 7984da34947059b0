// Grasp execution (paper §III): approach until first contact, back off, kinematic closing, contacts,
// Ferrari-Canny quality; robust quality under pose and friction noise.
#include "medial_grasp/sim/grasp_executor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hand_collision.hpp"
#include "medial_grasp/sim/hand_kinematics.hpp"

namespace medial_grasp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// sin(10 deg): the steepest rise along Pd (an approach from below) that ExecutorOptions::support_lift raises.
constexpr double kMaxLiftedRise = 0.17364817766693033;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// One closing joint of a finger.
struct FingerJoint {
  int q = -1;             // index in q
  double sign = 1.0;      // closing direction
  double limit = 0.0;     // the limit in the closing direction
  std::vector<int> moved; // links with shapes this joint moves
  double radius = 0.0;    // bound on point displacement per unit of q
  std::vector<double> moved_radius;  // the same bound for each link of `moved`
};

struct Finger {
  std::vector<FingerJoint> joints;
  std::vector<int> links;  // links with shapes in this finger
};

/// A lower bound on a link's distance to the object, measured at the link pose X_OL: at any other
/// pose the link is at least `distance` minus the largest displacement of its bounding-box corners
/// away (every point of a box moves at most as far as its farthest corner under a rigid motion).
struct LinkBound {
  bool valid = false;
  double distance = 0.0;
  Eigen::Isometry3d X_OL = Eigen::Isometry3d::Identity();
  // Nearest points of the last exact query (link frame, object frame): carried along with the
  // link they bound the distance from above, which prunes the next query.
  bool has_points = false;
  Eigen::Vector3d p_link_L = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_object_O = Eigen::Vector3d::Zero();
};

/// The first-contact approach of one (Pd, Pt, roll, preshape), reused for every d_back.
struct ApproachCache {
  bool valid = false;
  Eigen::Vector3d approach_O = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_O = Eigen::Vector3d::Zero();
  double roll = 0.0;
  std::string preshape;
  double t = 0.0;
  bool contact = false;
  int steps = 0;
  std::vector<LinkBound> bounds;
};

}  // namespace

struct GraspExecutor::Impl {
  const HandModel* model = nullptr;
  const GraspObject* object = nullptr;
  ExecutorOptions options;
  HandKinematics kinematics;
  HandCollision collision;
  std::vector<Finger> fingers;
  std::vector<int> finger_of_link;   // -1: static link
  std::vector<int> shape_links;      // links with shapes
  std::vector<std::vector<int>> obstacles;  // per link: links it must not hit while closing
  std::map<std::string, double> reach_by_preshape;
  std::vector<LinkBound> bounds;  // per link, valid within one run()
  ApproachCache approach_cache;
  // Closing: per link, the object triangles near it (exact queries over a short list instead of a
  // tree search; rebuilt when the link has moved too far for the list to be complete).
  std::vector<LocalTriangles> local;
  bool use_local = false;
  // Height of the object's highest vertex above the support plane [m].
  double object_top = kInf;
  // Approach: links whose coarse bound is below this use local lists too [m].
  static constexpr double kApproachListReach = 0.02;

  Impl(const HandModel& m, const GraspObject& o, ExecutorOptions opt)
      : model(&m), object(&o), options(std::move(opt)), kinematics(m), collision(m, o) {}

  double target_gap() const { return 0.5 * (options.contact_band_min + options.contact_band_max); }

  void setup();
  // The hand point that travels along the approach line through the target: the palm centre, or
  // with the grasp centre point convention the origin of the model's "gcp" frame (when it has one).
  Eigen::Vector3d approach_point_H() const {
    if (options.convention == ApproachConvention::kGraspCenterPoint && gcp_point_H.allFinite()) return gcp_point_H;
    return model->description().palm_center_H;
  }
  Eigen::Vector3d gcp_point_H = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double reach(const std::string& preshape, const Eigen::VectorXd& q);
  double min_object_distance(const std::vector<Eigen::Isometry3d>& X_OL, const Eigen::Vector3d& shift);
  double lower_bound(int link, const Eigen::Isometry3d& X_OL) const;
  // Height of the link's lowest bounding-box corner above the support plane at X_OL [m].
  double support_height(int link, const Eigen::Isometry3d& X_OL) const;
  LinkProximity query(int link, const Eigen::Isometry3d& X_OL, double cutoff);
  LinkProximity local_query(int link, const Eigen::Isometry3d& X_OL, double cutoff);
  GraspResult run(const GraspCandidate& candidate, const Eigen::Matrix3d* R_noise,
                  const Eigen::Vector3d* p_noise, double friction);
  Eigen::Matrix3d orientation(const Eigen::Vector3d& approach, double roll) const;
};

void GraspExecutor::Impl::setup() {
  object_top = -kInf;
  for (const auto& v : object->mesh().vertices) object_top = std::max(object_top, options.support_normal.dot(v) - options.support_offset);
  const auto& links = model->links();
  // The gcp frame is fixed to the hand base: any preshape gives its point.
  const std::string& preshape = model->description().default_preshape;
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name != "gcp" || model->description().find_preshape(preshape) == nullptr) continue;
    gcp_point_H = kinematics.link_poses(model->preshape_q(preshape), Eigen::Isometry3d::Identity())[i].translation();
  }
  const auto& joints = model->joints();
  finger_of_link.assign(links.size(), -1);
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (collision.has_shapes(static_cast<int>(i))) shape_links.push_back(static_cast<int>(i));
  }
  for (const auto& f : model->description().fingers) {
    Finger finger;
    for (std::size_t k = 0; k < f.joints.size(); ++k) {
      const HandJoint& j = joints[static_cast<std::size_t>(model->joint_index(f.joints[k]))];
      FingerJoint fj;
      fj.q = j.q_index;
      fj.sign = f.closing_direction[k];
      fj.limit = fj.sign > 0 ? j.upper : j.lower;
      double max_radius = 0.0;
      for (int link : shape_links) {
        if (!model->is_descendant(link, j.child_link)) continue;
        fj.moved.push_back(link);
        // Path length from the joint origin to the link frame plus the link's farthest corner.
        double path = 0.0;
        for (int l = link; l != j.child_link;) {
          const HandJoint& pj = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(l)].parent_joint)];
          path += pj.X_PJ.translation().norm();
          l = pj.parent_link;
        }
        double corner = 0.0;
        for (const auto& c : collision.corners_L(link)) corner = std::max(corner, c.norm());
        max_radius = std::max(max_radius, path + corner);
        fj.moved_radius.push_back(j.type == HandJoint::Type::kPrismatic ? 1.0 : std::max(path + corner, 1e-6));
      }
      fj.radius = j.type == HandJoint::Type::kPrismatic ? 1.0 : std::max(max_radius, 1e-6);
      finger.joints.push_back(fj);
    }
    if (!finger.joints.empty()) finger.links = finger.joints.front().moved;
    for (int link : finger.links) finger_of_link[static_cast<std::size_t>(link)] = static_cast<int>(fingers.size());
    fingers.push_back(std::move(finger));
  }
  // Closing obstacles: links with shapes not in the same finger, except the parent link and pairs
  // that already touch in the zero pose (adjacent by construction, like an SRDF's defaults).
  obstacles.assign(links.size(), {});
  if (!options.self_collision) return;
  const auto& X = kinematics.link_poses(Eigen::VectorXd::Zero(model->dof()), Eigen::Isometry3d::Identity());
  // Links that only rotate about axes parallel to `a` keep their extent along `a` in every
  // configuration: two such links with disjoint extents never meet (side-by-side fingers).
  auto rotates_only_about = [&](int link, const Eigen::Vector3d& a) {
    for (int l = link; links[static_cast<std::size_t>(l)].parent_joint >= 0;) {
      const HandJoint& j = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(l)].parent_joint)];
      if (j.type != HandJoint::Type::kFixed) {
        const Eigen::Vector3d axis_H = X[static_cast<std::size_t>(j.child_link)].linear() * j.axis_J;
        if (j.type == HandJoint::Type::kPrismatic ? std::abs(axis_H.dot(a)) > 1e-9
                                                  : axis_H.cross(a).norm() > 1e-9) {
          return false;
        }
      }
      l = j.parent_link;
    }
    return true;
  };
  auto extent = [&](int link, const Eigen::Vector3d& a) {
    double lo = kInf, hi = -kInf;
    for (const auto& c : collision.corners_L(link)) {
      const double v = a.dot(X[static_cast<std::size_t>(link)] * c);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    return std::make_pair(lo, hi);
  };
  for (int a : shape_links) {
    const int fa = finger_of_link[static_cast<std::size_t>(a)];
    if (fa < 0) continue;
    const HandJoint& pa = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(a)].parent_joint)];
    const int parent = pa.parent_link;
    const Eigen::Vector3d axis = X[static_cast<std::size_t>(a)].linear() * pa.axis_J;
    for (int b : shape_links) {
      if (b == a || b == parent || finger_of_link[static_cast<std::size_t>(b)] == fa) continue;
      if (collision.link_link(a, X[static_cast<std::size_t>(a)], b, X[static_cast<std::size_t>(b)], 0.0) <= 0.0) continue;
      if (pa.type == HandJoint::Type::kRevolute && rotates_only_about(a, axis) && rotates_only_about(b, axis)) {
        const auto ea = extent(a, axis), eb = extent(b, axis);
        if (ea.second < eb.first - 1e-6 || eb.second < ea.first - 1e-6) continue;
      }
      obstacles[static_cast<std::size_t>(a)].push_back(b);
    }
  }
}

double GraspExecutor::Impl::reach(const std::string& preshape, const Eigen::VectorXd& q) {
  auto it = reach_by_preshape.find(preshape);
  if (it != reach_by_preshape.end()) return it->second;
  const auto& X = kinematics.link_poses(q, Eigen::Isometry3d::Identity());
  double r = 0.0;
  const Eigen::Vector3d p = approach_point_H();
  for (int link : shape_links) {
    for (const auto& c : collision.corners_L(link)) r = std::max(r, (X[static_cast<std::size_t>(link)] * c - p).norm());
  }
  reach_by_preshape[preshape] = r;
  return r;
}

double GraspExecutor::Impl::lower_bound(int link, const Eigen::Isometry3d& X_OL) const {
  const LinkBound& b = bounds[static_cast<std::size_t>(link)];
  if (!b.valid) return collision.coarse_bound(link, X_OL);
  double moved = 0.0;
  for (const auto& c : collision.corners_L(link)) moved = std::max(moved, (X_OL * c - b.X_OL * c).squaredNorm());
  return b.distance - std::sqrt(moved);
}

double GraspExecutor::Impl::support_height(int link, const Eigen::Isometry3d& X_OL) const {
  double lowest = kInf;
  for (const auto& c : collision.corners_L(link)) lowest = std::min(lowest, options.support_normal.dot(X_OL * c));
  return lowest - options.support_offset;
}

LinkProximity GraspExecutor::Impl::query(int link, const Eigen::Isometry3d& X_OL, double cutoff) {
  LinkBound& b = bounds[static_cast<std::size_t>(link)];
  const double upper = b.has_points ? (X_OL * b.p_link_L - b.p_object_O).norm() : kInf;
  LinkProximity p;
  if (use_local) {
    p = local_query(link, X_OL, cutoff);
  } else if (collision.coarse_bound(link, X_OL) < kApproachListReach) {
    // Approach, a link near the object: a short list, exact up to kApproachListReach (a larger
    // distance is reported as that lower bound, a safe step).
    p = local_query(link, X_OL, std::min(cutoff, kApproachListReach));
  } else {
    p = collision.link_object(link, X_OL, cutoff, upper);
  }
  b.valid = std::isfinite(p.distance);
  b.distance = p.distance;
  b.X_OL = X_OL;
  if (p.exact && p.p_link_O.allFinite() && p.p_object_O.allFinite()) {
    b.has_points = true;
    b.p_link_L = X_OL.inverse() * p.p_link_O;
    b.p_object_O = p.p_object_O;
  }
  return p;
}

LinkProximity GraspExecutor::Impl::local_query(int link, const Eigen::Isometry3d& X_OL, double cutoff) {
  // Beyond the object's bounding volumes: no triangle is needed.
  const double coarse = collision.coarse_bound(link, X_OL);
  if (coarse > cutoff) {
    LinkProximity out;
    out.distance = coarse;
    return out;
  }
  // The list holds every triangle within `radius` of the link at its pose then; every point of the
  // link has moved at most `moved` since, so unlisted triangles are further than radius - moved.
  constexpr double kMargin = 0.005;
  LocalTriangles& L = local[static_cast<std::size_t>(link)];
  auto moved_since = [&]() {
    double m = 0.0;
    for (const auto& c : collision.corners_L(link)) m = std::max(m, (X_OL * c - L.X_OL * c).squaredNorm());
    return std::sqrt(m);
  };
  double moved = L.valid ? moved_since() : kInf;
  if (!L.valid || moved >= L.radius - cutoff) {
    collision.gather_triangles(link, X_OL, cutoff + kMargin, &L);
    moved = 0.0;
  }
  LinkProximity p = collision.link_triangles(link, X_OL, L.faces, cutoff, L.nearest_face);
  if (p.distance > L.radius - moved) {  // incomplete: a nearer triangle may be unlisted
    const int hint = L.nearest_face;
    collision.gather_triangles(link, X_OL, cutoff + kMargin, &L);
    p = collision.link_triangles(link, X_OL, L.faces, cutoff, hint);
  }
  L.nearest_face = p.exact ? p.face : -1;
  return p;
}

double GraspExecutor::Impl::min_object_distance(const std::vector<Eigen::Isometry3d>& X_OL,
                                                const Eigen::Vector3d& shift) {
  // Links in the order of their lower bounds from earlier queries; a link whose bound is not below
  // the best distance so far cannot be the nearest and is not queried.
  std::vector<std::pair<double, int>> order;
  order.reserve(shape_links.size());
  for (int link : shape_links) {
    Eigen::Isometry3d X = X_OL[static_cast<std::size_t>(link)];
    X.translation() += shift;
    order.emplace_back(lower_bound(link, X), link);
  }
  std::sort(order.begin(), order.end());
  double best = kInf;
  for (const auto& [lb, link] : order) {
    if (lb >= best) break;
    Eigen::Isometry3d X = X_OL[static_cast<std::size_t>(link)];
    X.translation() += shift;
    const LinkProximity p = query(link, X, best);
    best = std::min(best, p.distance);
    if (best <= 0.0) return 0.0;
  }
  return best;
}

Eigen::Matrix3d GraspExecutor::Impl::orientation(const Eigen::Vector3d& approach, double roll) const {
  const HandDescription& d = model->description();
  const Eigen::Vector3d a_H = options.convention == ApproachConvention::kPalmNormal ? d.palm_normal_H
                                                                                    : d.gcp_approach_axis_H;
  Eigen::Vector3d r_H = d.finger_direction_H - d.finger_direction_H.dot(a_H) * a_H;
  r_H.normalize();
  const Eigen::Vector3d a_O = approach.normalized();
  Eigen::Vector3d r_O = Eigen::Vector3d::UnitZ() - a_O.z() * a_O;
  // Same switch as medial's roll_reference() (|Pd x z| < 1e-9; |z - (z.Pd) Pd| = |Pd x z|), so a
  // candidate's roll means the same finger direction in planner and executor (issue 5's frames).
  if (r_O.norm() < 1e-9) r_O = Eigen::Vector3d::UnitX() - a_O.x() * a_O;
  r_O.normalize();
  r_O = std::cos(roll) * r_O + std::sin(roll) * a_O.cross(r_O);
  Eigen::Matrix3d F_H, F_O;
  F_H << a_H, r_H, a_H.cross(r_H);
  F_O << a_O, r_O, a_O.cross(r_O);
  return F_O * F_H.transpose();
}

GraspResult GraspExecutor::Impl::run(const GraspCandidate& candidate, const Eigen::Matrix3d* R_noise,
                                     const Eigen::Vector3d* p_noise, double friction) {
  const auto t_start = std::chrono::steady_clock::now();
  if (!candidate.approach_O.allFinite() || candidate.approach_O.norm() < 1e-9 ||
      !candidate.target_O.allFinite() || !std::isfinite(candidate.roll) ||
      !std::isfinite(candidate.d_back) || candidate.d_back < 0.0) {
    std::ostringstream s;
    s << "GraspExecutor: candidate " << candidate.id << " has a zero or non-finite approach, a "
      << "non-finite target or roll, or a negative d_back (" << candidate.d_back << ")";
    throw std::invalid_argument(s.str());
  }
  const std::string preshape = candidate.preshape.empty() ? model->description().default_preshape
                                                          : candidate.preshape;
  const Eigen::VectorXd q0 = model->preshape_q(preshape);  // throws for unknown preshapes
  GraspResult result;
  result.candidate = candidate;
  result.candidate.preshape = preshape;
  result.friction = friction;
  result.joint_names = model->joint_names();
  result.preshape_joints.assign(q0.data(), q0.data() + q0.size());
  result.tool_frame = model->description().find_preshape(preshape)->tool_frame;

  Eigen::Vector3d Pd = candidate.approach_O.normalized();
  Eigen::Matrix3d R_OH = orientation(Pd, candidate.roll);
  Eigen::Vector3d Pt = candidate.target_O;
  if (R_noise != nullptr) {
    R_OH = *R_noise * R_OH;
    Pd = *R_noise * Pd;
    Pt += *p_noise;
  }
  const Eigen::Vector3d p_HP = approach_point_H();
  const double r_hand = reach(preshape, q0);
  const double clear = object->bounding_radius() + r_hand + options.start_margin;
  const double s0 = (Pt - object->bounding_center()).dot(Pd) + clear;
  const double t_max = 2.0 * clear;
  auto base_at = [&](double t) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = R_OH;
    X.translation() = Pt + (t - s0) * Pd - R_OH * p_HP;
    return X;
  };

  // 1-2. Approach: link poses from Simbody once, then translated along Pd (a rigid motion).
  std::vector<Eigen::Isometry3d> X0 = kinematics.link_poses(q0, base_at(0.0));
  // With the table: its distance at approach parameter t is height0 + t (n . Pd), a rigid
  // translation; a second obstacle beside the object.
  const Eigen::Vector3d& n_support = options.support_normal;
  double height0 = kInf;
  if (options.support_obstacle) {
    for (int link : shape_links) height0 = std::min(height0, support_height(link, X0[static_cast<std::size_t>(link)]));
  }
  const double height_rate = n_support.dot(Pd);
  // A level approach or one from above that would start under the table is raised to clear it,
  // the whole path at once (base_at follows Pt), if its target stays within the object's height.
  if (options.support_obstacle && options.support_lift > 0.0 && height0 <= 0.0 && height_rate <= kMaxLiftedRise) {
    const double lift = options.support_lift - height0;
    if (n_support.dot(Pt) - options.support_offset + lift <= object_top) {
      Pt += lift * n_support;
      for (auto& X : X0) X.translation() += lift * n_support;
      height0 = options.support_lift;
      result.candidate.target_O += lift * n_support;
      result.support_lift = lift;
    }
  }
  const bool starts_below = height0 <= 0.0;
  const double band = options.contact_band_max;
  const double gap = target_gap();
  // Verified (non-conservative) steps shorter than every link's thickness along Pd cannot carry a
  // link through a wall: it would overlap the wall after the step.
  double thickness = kInf;
  for (int link : shape_links) {
    const auto& c = collision.corners_L(link);
    const Eigen::Matrix3d& R = X0[static_cast<std::size_t>(link)].linear();
    for (std::size_t k = 0; k + 8 <= c.size(); k += 8) {
      double lo = kInf, hi = -kInf;
      for (std::size_t m = k; m < k + 8; ++m) {
        const double v = Pd.dot(R * c[m]);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      thickness = std::min(thickness, hi - lo);
    }
  }
  const double verified_max = std::max(options.coarse_step, 0.9 * thickness);
  double verified = options.coarse_step;
  double t = 0.0;
  bool contact = false;
  int steps = 0;
  auto approach_distance = [&](double at) {
    return std::min(min_object_distance(X0, at * Pd), height0 + at * height_rate);
  };
  // The approach does not depend on d_back: reuse the last one for the same (Pd, Pt, roll, preshape).
  ApproachCache& cache = approach_cache;
  const bool cacheable = R_noise == nullptr;
  const bool reuse = cacheable && cache.valid && cache.approach_O == candidate.approach_O &&
                     cache.target_O == candidate.target_O && cache.roll == candidate.roll &&
                     cache.preshape == preshape;
  bounds.assign(model->links().size(), LinkBound{});
  local.assign(model->links().size(), LocalTriangles{});
  if (reuse) {
    t = cache.t;
    contact = cache.contact;
    steps = cache.steps;
    bounds = cache.bounds;
  }
  while (!reuse && !starts_below && t <= t_max && steps < options.max_approach_iterations) {
    ++steps;
    const double d = approach_distance(t);
    if (d <= band && d > 0.0) {
      contact = true;
      break;
    }
    const double safe = d - gap;
    if (safe >= verified) {
      t += safe;
      verified = options.coarse_step;
      continue;
    }
    // Short conservative step (sliding past the object): take a verified step instead, growing
    // while nothing is hit, and bisect on penetration.
    double lo = t, hi = t + verified;
    const double d_hi = approach_distance(hi);
    ++steps;
    if (d_hi > band) {
      t = hi;
      verified = std::min(2.0 * verified, verified_max);
      continue;
    }
    if (d_hi > 0.0) {
      t = hi;
      contact = true;
      break;
    }
    for (int k = 0; k < 40; ++k) {
      const double mid = 0.5 * (lo + hi);
      const double d_mid = approach_distance(mid);
      ++steps;
      if (d_mid <= 0.0) {
        hi = mid;
      } else if (d_mid > band) {
        lo = mid;
      } else {
        lo = mid;
        break;
      }
    }
    t = lo;
    contact = true;
    break;
  }
  if (cacheable && !reuse) {
    cache.valid = true;
    cache.approach_O = candidate.approach_O;
    cache.target_O = candidate.target_O;
    cache.roll = candidate.roll;
    cache.preshape = preshape;
    cache.t = t;
    cache.contact = contact;
    cache.steps = steps;
    cache.bounds = bounds;
  }
  result.approach_steps = steps;
  result.approach_contact = contact;
  result.starts_below_support = starts_below;
  result.approach_ms = ms_since(t_start);

  // Without contact: report the pose with the palm centre at the target, fingers in the preshape.
  const double t_close = contact ? t - candidate.d_back : s0;
  Eigen::Isometry3d X_OH = base_at(t_close);
  result.X_OH = X_OH;
  result.X_OH_pregrasp = base_at(t_close - options.pregrasp_distance);
  Eigen::VectorXd q = q0;
  const auto t_close_start = std::chrono::steady_clock::now();
  int close_steps = 0;

  if (contact) {
    // 3. Close: every finger's active joints advance together by a step bounded by the largest
    // point displacement on the finger; a joint stops when a link it moves touches or at its limit.
    std::vector<std::vector<char>> active(fingers.size());
    std::vector<double> floor(fingers.size(), options.coarse_step);
    std::vector<Eigen::VectorXd> q_prev(fingers.size());
    for (std::size_t f = 0; f < fingers.size(); ++f) {
      active[f].assign(fingers[f].joints.size(), 1);
      for (std::size_t k = 0; k < fingers[f].joints.size(); ++k) {
        const FingerJoint& fj = fingers[f].joints[k];
        if (fj.sign * (fj.limit - q[fj.q]) <= 0.0) active[f][k] = 0;
      }
    }
    std::vector<double> dist_obj(model->links().size(), kInf), dist_static(model->links().size(), kInf),
        dist_moving(model->links().size(), kInf);
    std::vector<char> provisional(model->links().size(), 0);
    std::vector<char> finger_moving(fingers.size(), 0);
    local.assign(model->links().size(), LocalTriangles{});
    use_local = true;
    while (close_steps < options.max_close_iterations) {
      bool any = false;
      for (std::size_t f = 0; f < fingers.size(); ++f) {
        finger_moving[f] = std::any_of(active[f].begin(), active[f].end(), [](char a) { return a != 0; });
        any = any || finger_moving[f];
      }
      if (!any) break;
      ++close_steps;
      const auto& X = kinematics.link_poses(q, X_OH);
      const double skip_distance = options.max_finger_step + gap;
      // Distances from the object are exact below the cutoff (local triangle lists); one of at
      // least skip_distance limits no step, so "at least skip_distance" is all that is needed.
      const double cutoff = skip_distance;
      const double link_cutoff = options.max_finger_step * 2.0 + band;
      bool reverted = false;
      for (std::size_t f = 0; f < fingers.size(); ++f) {
        if (!finger_moving[f]) continue;
        bool penetrating = false;
        for (int link : fingers[f].links) {
          const auto li = static_cast<std::size_t>(link);
          // A distance of at least max_finger_step + gap neither limits the step nor stops a joint.
          // A link that cannot touch (bound above the band) is queried only if it limits the step
          // (below); until then its bound stands in for its distance.
          const double lb = lower_bound(link, X[li]);
          provisional[li] = lb > band && lb < skip_distance;
          dist_obj[li] = lb > band ? lb : query(link, X[li], cutoff).distance;
          dist_static[li] = kInf;
          dist_moving[li] = kInf;
          for (int b : obstacles[li]) {
            const double d = collision.link_link(link, X[li], b, X[static_cast<std::size_t>(b)], link_cutoff);
            const int fb = finger_of_link[static_cast<std::size_t>(b)];
            if (fb >= 0 && finger_moving[static_cast<std::size_t>(fb)]) {
              dist_moving[li] = std::min(dist_moving[li], d);
            } else {
              dist_static[li] = std::min(dist_static[li], d);
            }
          }
          if (options.support_obstacle) dist_static[li] = std::min(dist_static[li], support_height(link, X[li]));
          if (std::min({dist_obj[li], dist_static[li], dist_moving[li]}) <= 0.0) penetrating = true;
        }
        if (penetrating) {
          if (q_prev[f].size() == 0 || floor[f] < 1e-5) {
            // Starts in collision (or cannot resolve): freeze the finger where it is.
            if (q_prev[f].size() != 0) {
              for (const auto& fj : fingers[f].joints) q[fj.q] = q_prev[f][fj.q];
            }
            std::fill(active[f].begin(), active[f].end(), 0);
          } else {
            for (const auto& fj : fingers[f].joints) q[fj.q] = q_prev[f][fj.q];
            floor[f] *= 0.5;
          }
          reverted = true;
        }
      }
      if (reverted) continue;  // recompute poses with the reverted fingers
      for (std::size_t f = 0; f < fingers.size(); ++f) {
        if (!finger_moving[f]) continue;
        Finger& finger = fingers[f];
        // Stop joints whose moved links touch.
        for (std::size_t k = 0; k < finger.joints.size(); ++k) {
          if (!active[f][k]) continue;
          for (int link : finger.joints[k].moved) {
            const auto li = static_cast<std::size_t>(link);
            if (std::min({dist_obj[li], dist_static[li], dist_moving[li]}) <= band) {
              active[f][k] = 0;
              break;
            }
          }
        }
        // Joint step: each link may move by at most its clearance (half of it towards a moving
        // finger), bounded with the radii of the active joints that move that link; no point of
        // the finger moves by more than max_finger_step, and by at least floor (verified steps).
        double radius = 0.0;
        for (std::size_t k = 0; k < finger.joints.size(); ++k) {
          if (active[f][k]) radius += finger.joints[k].radius;
        }
        if (radius <= 0.0) continue;
        double step = kInf;
        // The step limited by the exact distances: a provisional (bound) distance that would limit
        // it is replaced by the exact one and the step recomputed; exact >= bound, so the result
        // equals the step from exact distances for every link.
        for (;;) {
          step = kInf;
          std::size_t limiting = static_cast<std::size_t>(-1);
          for (int link : finger.links) {
            const auto li = static_cast<std::size_t>(link);
            double r = 0.0;
            for (std::size_t k = 0; k < finger.joints.size(); ++k) {
              if (!active[f][k]) continue;
              const auto& moved = finger.joints[k].moved;
              for (std::size_t m = 0; m < moved.size(); ++m) {
                if (moved[m] == link) r += finger.joints[k].moved_radius[m];
              }
            }
            if (r <= 0.0) continue;
            const double by_object = (dist_obj[li] - gap) / r;
            const double by_links = std::min(dist_static[li] - gap, 0.5 * (dist_moving[li] - gap)) / r;
            if (by_links <= step && by_links <= by_object) {
              step = by_links;
              limiting = static_cast<std::size_t>(-1);
            }
            if (by_object < step) {
              step = by_object;
              limiting = provisional[li] ? li : static_cast<std::size_t>(-1);
            }
          }
          if (limiting == static_cast<std::size_t>(-1)) break;
          dist_obj[limiting] = query(static_cast<int>(limiting), X[limiting], cutoff).distance;
          provisional[limiting] = 0;
        }
        step = std::min(std::max(step, floor[f] / radius), options.max_finger_step / radius);
        q_prev[f] = q;
        for (std::size_t k = 0; k < finger.joints.size(); ++k) {
          if (!active[f][k]) continue;
          const FingerJoint& fj = finger.joints[k];
          double v = q[fj.q] + fj.sign * step;
          if (fj.sign * (v - fj.limit) >= 0.0) {
            v = fj.limit;
            active[f][k] = 0;
          }
          q[fj.q] = v;
        }
      }
    }
  }
  use_local = false;
  result.close_steps = close_steps;
  result.final_joints.assign(q.data(), q.data() + q.size());
  const auto& X = kinematics.link_poses(q, X_OH);
  result.X_OT = X[static_cast<std::size_t>(model->link_index(result.tool_frame))];

  // 4. Contacts: every link within the band; normal into the object, merged per link.
  if (contact) {
    for (int link : shape_links) {
      const auto li = static_cast<std::size_t>(link);
      if (lower_bound(link, X[li]) > band + 1e-9) continue;
      const LinkProximity p = collision.link_object(link, X[li], band + 2e-9);
      if (!p.exact || p.distance > band + 1e-9) continue;
      // A touching pair for which FCL gave no points (HandCollision::link_object): no contact.
      if (!p.p_object_O.allFinite() || !p.p_link_O.allFinite()) continue;
      // Normal: the minimum-distance direction from the link to the object (right for face, edge
      // and vertex contacts alike); at gaps below 10 um, the inward face normal, oriented from the
      // link to the object (open or inconsistently wound meshes).
      const Eigen::Vector3d dir = p.p_object_O - p.p_link_O;
      Eigen::Vector3d n = p.face >= 0 ? Eigen::Vector3d(-object->face_normal(p.face)) : Eigen::Vector3d::Zero();
      if (dir.norm() > 1e-5) {
        n = dir.normalized();
      } else if (n.squaredNorm() < 0.5) {
        if (dir.norm() < 1e-12) continue;
        n = dir.normalized();
      } else if (dir.norm() > 1e-9 && n.dot(dir) < 0.0) {
        n = -n;
      }
      auto add_contact = [&](const Eigen::Vector3d& p_object, const Eigen::Vector3d& normal) {
        for (auto& c : result.contacts) {
          if (c.link == model->links()[li].name && (c.position - p_object).norm() < options.merge_distance) return;
        }
        result.contacts.push_back(Contact{p_object, normal, model->links()[li].name});
      };
      add_contact(p.p_object_O, n);
      // Contact patch: the link's box corners within patch_tolerance of the object touch too (the
      // corners of a pad lying on a face); normal from the corner to its nearest object point, or
      // the contact's normal when the corner is closer than 10 um.
      if (options.patch_tolerance > 0.0) {
        for (const auto& c : collision.corners_L(link)) {
          const Eigen::Vector3d c_O = X[li] * c;
          const LinkProximity q = collision.point_object(c_O, options.patch_tolerance);
          if (!q.exact || q.distance > options.patch_tolerance) continue;
          const Eigen::Vector3d d = q.p_object_O - c_O;
          add_contact(q.p_object_O, d.norm() > 1e-5 ? Eigen::Vector3d(d.normalized()) : n);
        }
      }
    }
  }
  // Support plane.
  result.touches_support = starts_below;
  for (int link : shape_links) {
    if (support_height(link, X[static_cast<std::size_t>(link)]) < options.support_tolerance) result.touches_support = true;
  }
  result.close_ms = ms_since(t_close_start);

  // Quality.
  const auto t_quality = std::chrono::steady_clock::now();
  if (result.contacts.size() >= 2) {
    QualityOptions qo = options.quality;
    qo.friction = friction;
    result.quality = evaluate_grasp_quality(result.contacts, object->center_of_mass(), object->max_radius(), qo);
  }
  result.quality_ms = ms_since(t_quality);
  result.time_ms = ms_since(t_start);
  return result;
}

GraspExecutor::GraspExecutor(const HandModel& model, const GraspObject& object, ExecutorOptions options) {
  if (!model.loaded()) throw std::invalid_argument("GraspExecutor: the hand model is not loaded");
  const auto& o = options;
  if (!(o.contact_band_min > 0.0) || !(o.contact_band_max > o.contact_band_min) || !(o.coarse_step > 0.0) ||
      !(o.max_finger_step > 0.0) || !(o.start_margin >= 0.0) || !std::isfinite(o.pregrasp_distance) ||
      !(o.merge_distance >= 0.0) || !(o.patch_tolerance >= 0.0) || !(o.support_lift >= 0.0) ||
      !std::isfinite(o.support_lift) || o.max_approach_iterations < 1 || o.max_close_iterations < 1 ||
      std::abs(o.support_normal.norm() - 1.0) > 1e-6 || !std::isfinite(o.support_offset) ||
      o.robust.samples < 1 || !(o.robust.sigma_position >= 0.0) || !(o.robust.sigma_angle >= 0.0)) {
    std::ostringstream s;
    s << "GraspExecutor: options out of range (band [" << o.contact_band_min << ", " << o.contact_band_max
      << "], coarse_step " << o.coarse_step << ", max_finger_step " << o.max_finger_step << ", robust samples "
      << o.robust.samples << ")";
    throw std::invalid_argument(s.str());
  }
  impl_ = std::make_unique<Impl>(model, object, std::move(options));
  impl_->setup();
}

GraspExecutor::~GraspExecutor() = default;
GraspExecutor::GraspExecutor(GraspExecutor&&) noexcept = default;
GraspExecutor& GraspExecutor::operator=(GraspExecutor&&) noexcept = default;

const ExecutorOptions& GraspExecutor::options() const { return impl_->options; }

Eigen::Matrix3d GraspExecutor::hand_orientation(const Eigen::Vector3d& approach_O, double roll) const {
  if (!approach_O.allFinite() || approach_O.norm() < 1e-9 || !std::isfinite(roll)) {
    throw std::invalid_argument("GraspExecutor::hand_orientation: zero or non-finite approach or roll");
  }
  return impl_->orientation(approach_O, roll);
}

GraspResult GraspExecutor::execute(const GraspCandidate& candidate) {
  return impl_->run(candidate, nullptr, nullptr, impl_->options.quality.friction);
}

RobustQuality GraspExecutor::robust_quality(const GraspCandidate& candidate) {
  const RobustOptions& r = impl_->options.robust;
  std::seed_seq seq{static_cast<std::uint32_t>(r.seed), static_cast<std::uint32_t>(r.seed >> 32),
                    static_cast<std::uint32_t>(candidate.id), static_cast<std::uint32_t>(std::llround(candidate.roll * 1e6)),
                    static_cast<std::uint32_t>(std::llround(candidate.d_back * 1e6))};
  std::mt19937_64 rng(seq);
  std::normal_distribution<double> unit(0.0, 1.0);
  RobustQuality out;
  out.samples = r.samples;
  int fc = 0;
  double eps = 0.0;
  for (int i = 0; i < r.samples; ++i) {
    const Eigen::Vector3d w(unit(rng) * r.sigma_angle, unit(rng) * r.sigma_angle, unit(rng) * r.sigma_angle);
    const Eigen::Vector3d p(unit(rng) * r.sigma_position, unit(rng) * r.sigma_position, unit(rng) * r.sigma_position);
    const double mu = std::clamp(r.friction_mean + r.friction_sigma * unit(rng), 0.05, 2.0);
    const Eigen::Matrix3d R = w.norm() > 0.0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()
                                             : Eigen::Matrix3d::Identity();
    const GraspResult g = impl_->run(candidate, &R, &p, mu);
    if (g.quality.force_closure) ++fc;
    eps += g.quality.force_closure ? g.quality.epsilon : 0.0;
  }
  out.fc_rate = static_cast<double>(fc) / r.samples;
  out.epsilon_mean = eps / r.samples;
  return out;
}

GraspResult GraspExecutor::execute_robust(const GraspCandidate& candidate) {
  GraspResult g = execute(candidate);
  const auto t0 = std::chrono::steady_clock::now();
  g.robust = robust_quality(candidate);
  g.time_ms += ms_since(t0);
  return g;
}

}  // namespace medial_grasp
