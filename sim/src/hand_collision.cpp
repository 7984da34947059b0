// GraspObject and HandCollision: the only translation unit with FCL (box/cylinder/sphere vs an
// OBB-RSS tree of the object mesh, GJK of FCL's own solver).
#include "hand_collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <sstream>
#include <stdexcept>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>
#include <fcl/narrowphase/distance.h>

namespace medial_grasp {

CollisionCounters& collision_counters() {
  thread_local CollisionCounters counters;
  return counters;
}

struct GraspObject::Impl {
  std::string name;
  TriangleMesh mesh;
  Eigen::Vector3d center_of_mass;
  double max_radius = 0.0;
  Eigen::Vector3d bounding_center;
  double bounding_radius = 0.0;
  Eigen::Vector3d box_lo, box_hi;  // axis-aligned bounding box of the vertices
  std::vector<Eigen::Vector3d> face_normals;
  // Per face: bounding sphere (centre of the vertices' box, radius).
  std::vector<Eigen::Vector3d> face_centers;
  std::vector<double> face_radii;
  double max_face_radius = 0.0;
  // Uniform grid of the face centres (gather_triangles): cell (i, j, k) holds the faces
  // cell_faces[cell_start[c] .. cell_start[c + 1]), c = i + dims.x() * (j + dims.y() * k).
  Eigen::Vector3d grid_origin = Eigen::Vector3d::Zero();
  double cell_size = 1.0;
  Eigen::Vector3i dims = Eigen::Vector3i::Ones();
  std::vector<int> cell_start;
  std::vector<int> cell_faces;
  std::vector<Eigen::Vector4d> cell_spheres;  // per cell_faces entry: its face's centre and radius
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d u = (p - grid_origin) / cell_size;
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a) {
      c[a] = static_cast<int>(std::clamp(std::floor(u[a]), 0.0, static_cast<double>(dims[a] - 1)));
    }
    return c;
  }
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh;
};

GraspObject::GraspObject(const TriangleMesh& mesh, const Eigen::Vector3d& center_of_mass,
                         double max_radius, std::string name)
    : impl_(std::make_unique<Impl>()) {
  if (mesh.faces.empty()) throw std::invalid_argument("GraspObject: the mesh has no triangle");
  if (!center_of_mass.allFinite() || !std::isfinite(max_radius) || max_radius <= 0.0) {
    std::ostringstream s;
    s << "GraspObject: center_of_mass must be finite and max_radius > 0 (got " << max_radius << ")";
    throw std::invalid_argument(s.str());
  }
  const int n = static_cast<int>(mesh.vertices.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) throw std::invalid_argument("GraspObject: non-finite vertex");
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.faces.size());
  impl_->face_normals.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      if (t[static_cast<std::size_t>(k)] < 0 || t[static_cast<std::size_t>(k)] >= n) {
        std::ostringstream s;
        s << "GraspObject: face " << f << " indexes vertex " << t[static_cast<std::size_t>(k)]
          << " of " << n;
        throw std::invalid_argument(s.str());
      }
    }
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                           static_cast<std::size_t>(t[2]));
    const Eigen::Vector3d c = (mesh.vertices[static_cast<std::size_t>(t[1])] - mesh.vertices[static_cast<std::size_t>(t[0])])
                                  .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - mesh.vertices[static_cast<std::size_t>(t[0])]);
    const double norm = c.norm();
    impl_->face_normals.push_back(norm > 1e-300 ? Eigen::Vector3d(c / norm) : Eigen::Vector3d::Zero());
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& d = mesh.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d center = 0.5 * (a.cwiseMin(b).cwiseMin(d) + a.cwiseMax(b).cwiseMax(d));
    impl_->face_centers.push_back(center);
    impl_->face_radii.push_back(std::max({(a - center).norm(), (b - center).norm(), (d - center).norm()}));
  }
  for (double r : impl_->face_radii) impl_->max_face_radius = std::max(impl_->max_face_radius, r);
  // About two faces per cell, at most 128 cells along an axis.
  {
    Impl& o = *impl_;
    const Eigen::Vector3d extent = (hi - lo).cwiseMax(1e-9);
    const double per_cell = extent.prod() / std::max<double>(1.0, 0.5 * static_cast<double>(mesh.faces.size()));
    o.cell_size = std::max({std::cbrt(per_cell), extent.maxCoeff() / 128.0, 1e-6});
    o.grid_origin = lo;
    for (int a = 0; a < 3; ++a) {
      o.dims[a] = std::clamp(static_cast<int>(std::ceil(extent[a] / o.cell_size)), 1, 128);
    }
    const std::size_t cells = static_cast<std::size_t>(o.dims.x()) * static_cast<std::size_t>(o.dims.y()) *
                              static_cast<std::size_t>(o.dims.z());
    std::vector<int> cell(mesh.faces.size());
    o.cell_start.assign(cells + 1, 0);
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const Eigen::Vector3i c = o.cell_of(o.face_centers[f]);
      cell[f] = c.x() + o.dims.x() * (c.y() + o.dims.y() * c.z());
      ++o.cell_start[static_cast<std::size_t>(cell[f]) + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) o.cell_start[c + 1] += o.cell_start[c];
    o.cell_faces.resize(mesh.faces.size());
    std::vector<int> fill(o.cell_start.begin(), o.cell_start.end() - 1);
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      o.cell_faces[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell[f])]++)] = static_cast<int>(f);
    }
    o.cell_spheres.reserve(o.cell_faces.size());
    for (int f : o.cell_faces) {
      const auto fi = static_cast<std::size_t>(f);
      o.cell_spheres.emplace_back(o.face_centers[fi].x(), o.face_centers[fi].y(), o.face_centers[fi].z(), o.face_radii[fi]);
    }
  }
  impl_->name = std::move(name);
  impl_->mesh = mesh;
  impl_->center_of_mass = center_of_mass;
  impl_->max_radius = max_radius;
  impl_->bounding_center = 0.5 * (lo + hi);
  impl_->box_lo = lo;
  impl_->box_hi = hi;
  for (const auto& v : mesh.vertices) {
    impl_->bounding_radius = std::max(impl_->bounding_radius, (v - impl_->bounding_center).norm());
  }
  impl_->bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  impl_->bvh->beginModel(static_cast<int>(triangles.size()), n);
  impl_->bvh->addSubModel(mesh.vertices, triangles);
  impl_->bvh->endModel();
}

GraspObject::~GraspObject() = default;
GraspObject::GraspObject(GraspObject&&) noexcept = default;
GraspObject& GraspObject::operator=(GraspObject&&) noexcept = default;
const std::string& GraspObject::name() const { return impl_->name; }
const TriangleMesh& GraspObject::mesh() const { return impl_->mesh; }
const Eigen::Vector3d& GraspObject::center_of_mass() const { return impl_->center_of_mass; }
double GraspObject::max_radius() const { return impl_->max_radius; }
const Eigen::Vector3d& GraspObject::bounding_center() const { return impl_->bounding_center; }
double GraspObject::bounding_radius() const { return impl_->bounding_radius; }
const Eigen::Vector3d& GraspObject::face_normal(int face) const {
  return impl_->face_normals.at(static_cast<std::size_t>(face));
}
const GraspObject::Impl& GraspObject::impl() const { return *impl_; }

// ---------------------------------------------------------------------------------------------
namespace {

struct Shape {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d X_LS;
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // half extents of the shape's box (shape frame)
};

struct LinkShapes {
  std::vector<Shape> shapes;
  Eigen::Vector3d center_L = Eigen::Vector3d::Zero();
  double radius = 0.0;
  std::vector<Eigen::Vector3d> corners_L;
};

fcl::DistanceRequestd make_request(double rel_err) {
  fcl::DistanceRequestd request(true, false, rel_err, 0.0, 1e-7, fcl::GST_INDEP);
  return request;
}

/// Relative error allowed for queries whose bounding spheres are further apart than kFarBound: the
/// tree search stops earlier and the result, which may exceed the true distance by this factor, is
/// divided by (1 + kRelErr) so it stays a lower bound. Near queries are exact.
constexpr double kRelErr = 0.25;
constexpr double kFarBound = 0.005;

}  // namespace

struct HandCollision::Impl {
  const GraspObject* object = nullptr;
  std::vector<LinkShapes> links;
  fcl::DistanceRequestd request = make_request(0.0);
  fcl::DistanceRequestd far_request = make_request(kRelErr);
};

HandCollision::HandCollision(const HandModel& model, const GraspObject& object)
    : impl_(std::make_unique<Impl>()) {
  impl_->object = &object;
  impl_->links.resize(model.links().size());
  for (std::size_t i = 0; i < model.links().size(); ++i) {
    const HandLink& link = model.links()[i];
    LinkShapes& out = impl_->links[i];
    for (const auto& s : link.shapes) {
      Shape shape;
      shape.X_LS = s.X_LS;
      Eigen::Vector3d half = Eigen::Vector3d::Zero();
      switch (s.kind) {
        case HandLinkShape::Kind::kBox:
          shape.geometry = std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
          half = 0.5 * s.size;
          break;
        case HandLinkShape::Kind::kCylinder:
          shape.geometry = std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
          half = Eigen::Vector3d(s.size.x(), s.size.x(), 0.5 * s.size.y());
          break;
        case HandLinkShape::Kind::kSphere:
          shape.geometry = std::make_shared<fcl::Sphered>(s.size.x());
          half = Eigen::Vector3d::Constant(s.size.x());
          break;
        case HandLinkShape::Kind::kMesh:
          throw std::invalid_argument("HandCollision: link '" + link.name +
                                      "' uses a mesh collision geometry (" + s.mesh_path +
                                      "); the kinematic executor supports box, cylinder and sphere");
      }
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                                     (c & 4) ? half.z() : -half.z());
        out.corners_L.push_back(s.X_LS * corner);
      }
      shape.half = half;
      out.shapes.push_back(shape);
    }
    if (!out.corners_L.empty()) {
      Eigen::Vector3d lo = out.corners_L[0], hi = out.corners_L[0];
      for (const auto& c : out.corners_L) {
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
      }
      out.center_L = 0.5 * (lo + hi);
      for (const auto& c : out.corners_L) out.radius = std::max(out.radius, (c - out.center_L).norm());
    }
  }
}

HandCollision::~HandCollision() = default;

bool HandCollision::has_shapes(int link) const {
  return !impl_->links.at(static_cast<std::size_t>(link)).shapes.empty();
}
const Eigen::Vector3d& HandCollision::sphere_center_L(int link) const {
  return impl_->links.at(static_cast<std::size_t>(link)).center_L;
}
double HandCollision::sphere_radius(int link) const {
  return impl_->links.at(static_cast<std::size_t>(link)).radius;
}
const std::vector<Eigen::Vector3d>& HandCollision::corners_L(int link) const {
  return impl_->links.at(static_cast<std::size_t>(link)).corners_L;
}

double HandCollision::coarse_bound(int link, const Eigen::Isometry3d& X_OL) const {
  const LinkShapes& shapes = impl_->links.at(static_cast<std::size_t>(link));
  const GraspObject::Impl& object = impl_->object->impl();
  if (shapes.shapes.empty()) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d c = X_OL * shapes.center_L;
  const double sphere = (c - object.bounding_center).norm() - shapes.radius - object.bounding_radius;
  const Eigen::Vector3d outside = (object.box_lo - c).cwiseMax(c - object.box_hi).cwiseMax(0.0);
  return std::max(sphere, outside.norm() - shapes.radius);
}

LinkProximity HandCollision::link_object(int link, const Eigen::Isometry3d& X_OL, double cutoff,
                                         double upper_bound) const {
  const LinkShapes& shapes = impl_->links.at(static_cast<std::size_t>(link));
  const GraspObject::Impl& object = impl_->object->impl();
  LinkProximity out;
  out.distance = std::numeric_limits<double>::infinity();
  if (shapes.shapes.empty()) return out;
  const double bound = coarse_bound(link, X_OL);
  if (bound > cutoff) {
    out.distance = bound;
    return out;
  }
  const bool near = bound <= kFarBound;
  const fcl::DistanceRequestd& request = near ? impl_->request : impl_->far_request;
  const fcl::Transform3d identity = fcl::Transform3d::Identity();
  // The tree search starts from the cutoff (or just above a known upper bound, so the nearest
  // triangle itself is still found) instead of FCL's first-triangle guess: nodes further than the
  // seed are pruned at once, and a result still at the seed means "at least the seed".
  const double limit = std::min(cutoff, std::numeric_limits<double>::max());
  const double hinted = upper_bound + 1e-9 + 1e-9 * std::abs(upper_bound);
  const bool use_hint = std::isfinite(upper_bound) && upper_bound >= 0.0 && hinted < limit;
  for (int attempt = use_hint ? 0 : 1; attempt < 2; ++attempt) {
    const double seed = attempt == 0 ? hinted : limit;
    out.distance = std::numeric_limits<double>::infinity();
    out.exact = near;
    bool found = false;
    for (const auto& shape : shapes.shapes) {
      fcl::DistanceResultd result;
      result.min_distance = seed;
      // NaN marks nearest points FCL does not set (a touching pair: see point_object()).
      result.nearest_points[0] = result.nearest_points[1] =
          Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
      const fcl::Transform3d X_OS = X_OL * shape.X_LS;
      // Mesh first: FCL 0.7's shape-mesh order returns the nearest points swapped.
      fcl::distance(object.bvh.get(), identity, shape.geometry.get(), X_OS, request, result);
      ++collision_counters().object_calls;
      if (!(result.min_distance < seed)) {
        out.distance = std::min(out.distance, near ? seed : seed / (1.0 + kRelErr));
        continue;
      }
      // FCL reports a touching pair as a collision with min_distance and nearest_points unset or
      // garbage (uninitialised: (6.95e-310, -0.189, 6.95e-310) was seen); genuine results have
      // nearest points min_distance apart.
      const bool touching =
          !result.nearest_points[0].allFinite() || !result.nearest_points[1].allFinite() ||
          std::abs((result.nearest_points[0] - result.nearest_points[1]).norm() - result.min_distance) > 1e-6;
      if (touching) {
        result.nearest_points[0] = result.nearest_points[1] =
            Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
      }
      double d = touching ? 0.0 : std::max(result.min_distance, 0.0);
      if (!near) d /= 1.0 + kRelErr;
      if (d <= out.distance) {
        out.distance = d;
        out.p_object_O = result.nearest_points[0];
        out.p_link_O = result.nearest_points[1];
        out.face = static_cast<int>(result.b1);
        found = true;
      }
    }
    if (!found) out.exact = false;
    if (found || attempt == 1) break;  // a hinted search that found nothing is repeated unhinted
  }
  return out;
}

void HandCollision::gather_triangles(int link, const Eigen::Isometry3d& X_OL, double radius,
                                     LocalTriangles* out) const {
  const LinkShapes& shapes = impl_->links.at(static_cast<std::size_t>(link));
  const GraspObject::Impl& object = impl_->object->impl();
  out->valid = true;
  out->X_OL = X_OL;
  out->radius = radius;
  out->faces.clear();
  if (shapes.shapes.empty()) return;
  const Eigen::Vector3d c = X_OL * shapes.center_L;
  // Per shape: the object frame to the shape frame (its box is centred at the origin); the
  // shapes' box in the object frame, grown by the radius and the largest face radius.
  thread_local std::vector<std::pair<Eigen::Matrix3d, Eigen::Vector3d>> to_shape;
  to_shape.clear();
  Eigen::Vector3d box_lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d box_hi = -box_lo;
  for (const auto& shape : shapes.shapes) {
    const Eigen::Isometry3d X_OS = X_OL * shape.X_LS;
    const Eigen::Matrix3d R_SO = X_OS.linear().transpose();
    to_shape.emplace_back(R_SO, -(R_SO * X_OS.translation()));
    const Eigen::Vector3d half_O = X_OS.linear().cwiseAbs() * shape.half;
    box_lo = box_lo.cwiseMin(X_OS.translation() - half_O);
    box_hi = box_hi.cwiseMax(X_OS.translation() + half_O);
  }
  const double grow = radius + object.max_face_radius;
  const Eigen::Vector3d grow_lo = box_lo - Eigen::Vector3d::Constant(grow);
  const Eigen::Vector3d grow_hi = box_hi + Eigen::Vector3d::Constant(grow);
  if ((grow_lo.array() > object.box_hi.array()).any() || (grow_hi.array() < object.box_lo.array()).any()) return;
  const Eigen::Vector3i lo = object.cell_of(grow_lo);
  const Eigen::Vector3i hi = object.cell_of(grow_hi);
  for (int k = lo.z(); k <= hi.z(); ++k) {
    for (int j = lo.y(); j <= hi.y(); ++j) {
      const int row = object.dims.x() * (j + object.dims.y() * k);
      const auto begin = static_cast<std::size_t>(object.cell_start[static_cast<std::size_t>(row + lo.x())]);
      const auto end = static_cast<std::size_t>(object.cell_start[static_cast<std::size_t>(row + hi.x()) + 1]);
      for (std::size_t i = begin; i < end; ++i) {
        const Eigen::Vector4d& sphere = object.cell_spheres[i];
        const Eigen::Vector3d center = sphere.head<3>();
        const double reach = radius + shapes.radius + sphere.w();
        if ((center - c).squaredNorm() > reach * reach) continue;
        // Within `radius` of some shape's box (a superset of the triangles within `radius` of the link).
        for (std::size_t s = 0; s < to_shape.size(); ++s) {
          const Eigen::Vector3d p = to_shape[s].first * center + to_shape[s].second;
          const Eigen::Vector3d& h = shapes.shapes[s].half;
          if ((p - p.cwiseMax(-h).cwiseMin(h)).norm() - sphere.w() <= radius) {
            out->faces.push_back(object.cell_faces[i]);
            break;
          }
        }
      }
    }
  }
}

LinkProximity HandCollision::link_triangles(int link, const Eigen::Isometry3d& X_OL, const std::vector<int>& faces,
                                            double cutoff, int hint_face) const {
  const LinkShapes& shapes = impl_->links.at(static_cast<std::size_t>(link));
  const GraspObject::Impl& object = impl_->object->impl();
  LinkProximity out;
  out.distance = std::numeric_limits<double>::infinity();
  if (shapes.shapes.empty()) return out;
  // FCL's own narrow phase for its mesh-shape leaves (GJK, tolerance as in link_object's request).
  fcl::detail::GJKSolver_indep<double> solver;
  solver.gjk_tolerance = impl_->request.distance_tolerance;
  const auto& vertices = object.mesh.vertices;
  const fcl::Transform3d identity = fcl::Transform3d::Identity();
  double best = cutoff;
  bool found = false;
  thread_local std::vector<std::pair<double, int>> order;
  for (const auto& shape : shapes.shapes) {
    const Eigen::Isometry3d X_OS = X_OL * shape.X_LS;
    const Eigen::Matrix3d R_SO = X_OS.linear().transpose();
    const Eigen::Vector3d p_SO = -(R_SO * X_OS.translation());
    const fcl::Transform3d X(X_OS);
    const fcl::CollisionGeometryd* g = shape.geometry.get();
    auto exact = [&](int f) {
      const auto& t = object.mesh.faces[static_cast<std::size_t>(f)];
      double d = 0.0;
      fcl::Vector3d p_shape, p_tri;
      const Eigen::Vector3d& v0 = vertices[static_cast<std::size_t>(t[0])];
      const Eigen::Vector3d& v1 = vertices[static_cast<std::size_t>(t[1])];
      const Eigen::Vector3d& v2 = vertices[static_cast<std::size_t>(t[2])];
      switch (g->getNodeType()) {
        case fcl::GEOM_BOX:
          solver.shapeTriangleDistance(*static_cast<const fcl::Boxd*>(g), X, v0, v1, v2, identity, &d, &p_shape, &p_tri);
          break;
        case fcl::GEOM_CYLINDER:
          solver.shapeTriangleDistance(*static_cast<const fcl::Cylinderd*>(g), X, v0, v1, v2, identity, &d, &p_shape, &p_tri);
          break;
        default:
          solver.shapeTriangleDistance(*static_cast<const fcl::Sphered*>(g), X, v0, v1, v2, identity, &d, &p_shape, &p_tri);
          break;
      }
      ++collision_counters().triangle_calls;
      d = std::max(d, 0.0);
      if (d < best) {
        best = d;
        found = true;
        out.p_link_O = p_shape;
        out.p_object_O = p_tri;
        out.face = f;
      }
    };
    if (hint_face >= 0 && hint_face < static_cast<int>(object.mesh.faces.size())) {
      exact(hint_face);
      if (best <= 0.0) break;
    }
    // Lower bound per triangle: its bounding sphere against the shape's box, then the separation
    // along the box axes and the triangle normal (projections are 1-Lipschitz).
    order.clear();
    const Eigen::Vector3d& h = shape.half;
    for (int f : faces) {
      if (f == hint_face) continue;
      const auto fi = static_cast<std::size_t>(f);
      const Eigen::Vector3d p = R_SO * object.face_centers[fi] + p_SO;
      double lb = (p - p.cwiseMax(-h).cwiseMin(h)).norm() - object.face_radii[fi];
      if (lb >= best) continue;
      const auto& t = object.mesh.faces[fi];
      const Eigen::Vector3d a = R_SO * vertices[static_cast<std::size_t>(t[0])] + p_SO;
      const Eigen::Vector3d b = R_SO * vertices[static_cast<std::size_t>(t[1])] + p_SO;
      const Eigen::Vector3d c = R_SO * vertices[static_cast<std::size_t>(t[2])] + p_SO;
      const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
      lb = std::max(lb, (lo - h).cwiseMax(-h - hi).maxCoeff());
      const Eigen::Vector3d n = R_SO * object.face_normals[fi];
      lb = std::max(lb, std::abs(n.dot(a)) - n.cwiseAbs().dot(h));  // box centre is the origin
      if (lb < best) order.emplace_back(lb, f);
    }
    // Nearest bound first. The first exact distance usually ends the search, so it is taken before
    // the rest are ordered; only bounds below it (within GJK's own tolerance, 1e-7) go on a heap.
    if (order.empty()) continue;
    const auto nearest = std::min_element(order.begin(), order.end());
    if (nearest->first + 1e-9 < best) exact(nearest->second);
    if (best <= 0.0) break;
    *nearest = order.back();
    order.pop_back();
    order.erase(std::remove_if(order.begin(), order.end(),
                               [&](const std::pair<double, int>& e) { return e.first + 1e-9 >= best; }),
                order.end());
    const auto later = [](const std::pair<double, int>& a, const std::pair<double, int>& b) { return b < a; };
    std::make_heap(order.begin(), order.end(), later);
    for (auto end = order.end(); end != order.begin(); --end) {
      std::pop_heap(order.begin(), end, later);
      const auto [lb, f] = *(end - 1);
      if (lb + 1e-9 >= best) break;
      exact(f);
      if (best <= 0.0) break;
    }
    if (best <= 0.0) break;
  }
  out.distance = best;
  out.exact = found;
  return out;
}

double HandCollision::link_link(int a, const Eigen::Isometry3d& X_OA, int b,
                                const Eigen::Isometry3d& X_OB, double cutoff) const {
  const LinkShapes& A = impl_->links.at(static_cast<std::size_t>(a));
  const LinkShapes& B = impl_->links.at(static_cast<std::size_t>(b));
  if (A.shapes.empty() || B.shapes.empty()) return std::numeric_limits<double>::infinity();
  const double bound = (X_OA * A.center_L - X_OB * B.center_L).norm() - A.radius - B.radius;
  if (bound > cutoff) return bound;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& sa : A.shapes) {
    for (const auto& sb : B.shapes) {
      fcl::DistanceResultd result;
      fcl::distance(sa.geometry.get(), fcl::Transform3d(X_OA * sa.X_LS), sb.geometry.get(),
                    fcl::Transform3d(X_OB * sb.X_LS), impl_->request, result);
      ++collision_counters().link_calls;
      best = std::min(best, std::max(result.min_distance, 0.0));
    }
  }
  return best;
}

LinkProximity HandCollision::point_object(const Eigen::Vector3d& p_O, double cutoff) const {
  const GraspObject::Impl& object = impl_->object->impl();
  LinkProximity out;
  out.p_link_O = p_O;
  out.distance = cutoff;
  const Eigen::Vector3d outside = (object.box_lo - p_O).cwiseMax(p_O - object.box_hi).cwiseMax(0.0);
  if (outside.norm() > cutoff) {
    out.distance = outside.norm();
    return out;
  }
  // A sphere of negligible radius: FCL has no point primitive.
  static const auto point = std::make_shared<fcl::Sphered>(1e-9);
  fcl::DistanceResultd result;
  result.min_distance = cutoff;
  // NaN marks nearest points FCL does not set (see below).
  result.nearest_points[0] = result.nearest_points[1] =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const fcl::Transform3d identity = fcl::Transform3d::Identity();
  fcl::Transform3d X_OP = fcl::Transform3d::Identity();
  X_OP.translation() = p_O;
  fcl::distance(object.bvh.get(), identity, point.get(), X_OP, impl_->request, result);
  ++collision_counters().object_calls;
  if (!(result.min_distance < cutoff)) return out;
  out.exact = true;
  out.distance = std::max(result.min_distance, 0.0);
  const Eigen::Vector3d nearest = result.nearest_points[0];
  if (!nearest.allFinite() || std::abs((nearest - p_O).norm() - out.distance) > 1e-6) {
    // The point touches the surface: FCL reports a collision and sets neither nearest_points
    // nor a meaningful min_distance (before this check: contacts at (6.95e-310, -0.189,
    // 6.95e-310) on the salad bowl and the detergent); the point is its own nearest point.
    out.distance = 0.0;
    out.p_object_O = p_O;
    out.face = result.b1 >= 0 && static_cast<std::size_t>(result.b1) < object.mesh.faces.size()
                   ? static_cast<int>(result.b1)
                   : -1;
    return out;
  }
  out.p_object_O = result.nearest_points[0];
  out.face = static_cast<int>(result.b1);
  return out;
}

}  // namespace medial_grasp
