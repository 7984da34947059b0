// The eight parametric test objects of the paper (Fig. 1, Table I); dimensions in paper_objects.hpp.
#include "medial_grasp/perception/paper_objects.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "medial_grasp/perception/mesh_query.hpp"
#include "mesh_builder.hpp"

namespace medial_grasp {
namespace {

using detail::Ring;
using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

// Every object is built with edges of at most kEdge (5 mm), the 0.34 m salad bowl kBowlEdge (1 cm).
constexpr double kEdge = 0.005;
constexpr double kBowlEdge = 0.010;

// Quarter arcs etc. as polylines.
std::vector<Vector2d> arc(const Vector2d& c, double r, double a0, double a1, double max_edge) {
  const int n = std::max(2, static_cast<int>(std::ceil(std::abs(a1 - a0) * r / max_edge)));
  std::vector<Vector2d> out;
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    out.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  }
  return out;
}

void append(std::vector<Vector2d>* a, const std::vector<Vector2d>& b) { a->insert(a->end(), b.begin(), b.end()); }

// Bread box: 0.165 long, 0.108 wide, vertical sides 0.052 high, barrel-vaulted lid up to 0.080,
// standing on one end (its length along z, the lid towards +y). The paper's bread box stands so:
// section II-D.6 names it as the object whose planes hold "a star with ring structure, followed by
// planes with ... preference direction structure", the slices of an upright box (its ends, then
// the H-shaped medial axis of its cross-section, Fig. 5b). Lying on its base, its support-plane
// slices are rectangular rings with diagonal spikes and the horizontal central sheet instead.
TriangleMesh bread_box() {
  const double L = 0.165, W = 0.108, h_side = 0.052, H = 0.080;
  const double sag = H - h_side;
  const double R = (W * W / 4 + sag * sag) / (2 * sag);  // lid arc through both edges and apex
  const double half = std::asin(W / 2 / R);
  // Cross-section in (x, y), centred on its bounding box: base at y = -H/2, lid apex at +H/2.
  std::vector<Vector2d> poly{{W / 2, -H / 2}};
  // Arc from the +x edge over the lid to the -x edge.
  auto lid = arc(Vector2d(0.0, H / 2 - R), R, kPi / 2 - half, kPi / 2 + half, kEdge);
  append(&poly, lid);
  poly.emplace_back(-W / 2, -H / 2);
  TriangleMesh m;
  detail::add_extrusion(poly, 2, 0.0, L, kEdge, &m);
  return m;
}

// Toblerone-like chocolates box: equilateral triangle, side 0.049, 0.245 long, standing on a
// triangular end (axis z). The paper's prism stands: section II-D.6 names it as the object whose
// top planes hold "a star with ring structure, followed by planes with star", the profile of an
// upright triangular prism (a lying one gives chains and pairs of lines in support-plane slices).
TriangleMesh prismatic_box() {
  const double a = 0.049, L = 0.245;
  const double h = a * std::sqrt(3.0) / 2;
  const std::vector<Vector2d> tri{{-a / 2, -h / 2}, {a / 2, -h / 2}, {0.0, h / 2}};
  TriangleMesh m;
  detail::add_extrusion(tri, 2, 0.0, L, kEdge, &m);
  return m;
}

// Salt can: cylinder d 0.078, h 0.115 with 2 mm chamfered rims.
TriangleMesh salt_can() {
  const double R = 0.039, h = 0.115, c = 0.002;
  TriangleMesh m;
  detail::add_revolution({{0, 0}, {R - c, 0}, {R, c}, {R, h - c}, {R - c, h}, {0, h}}, 0, 0, kEdge, &m);
  return m;
}

// Lofted bottle section: superellipse half widths (a, b), exponent p, height z.
struct Section {
  double z, a, b, p;
};

TriangleMesh loft_bottle(const std::vector<Section>& sections, int n) {
  std::vector<Ring> rings;
  for (std::size_t i = 0; i + 1 < sections.size(); ++i) {
    const Section& s0 = sections[i];
    const Section& s1 = sections[i + 1];
    const int steps = std::max(1, static_cast<int>(std::ceil(std::hypot(s1.z - s0.z, s1.a - s0.a) / kEdge)));
    for (int k = (i == 0 ? 0 : 1); k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      rings.push_back(detail::superellipse(s0.a + t * (s1.a - s0.a), s0.b + t * (s1.b - s0.b),
                                           s0.p + t * (s1.p - s0.p), s0.z + t * (s1.z - s0.z), n));
    }
  }
  TriangleMesh m;
  detail::add_loft(rings, true, true, kEdge, &m);
  return m;
}

void scale_mesh(double f, TriangleMesh* m) {
  for (auto& v : m->vertices) v *= f;
}

int ring_points(double a, double b) {
  return std::max(24, static_cast<int>(std::ceil(2.0 * kPi * std::max(a, b) / kEdge)));
}

// Detergent bottle, modelled below and scaled by kDetergentScale: rounded-rectangular body
// 0.0975 x 0.063, 0.171 high, shoulder to a neck of d 0.033 at 0.200, cap d 0.037 up to 0.219.
constexpr double kDetergentScale = 0.975;
TriangleMesh detergent() {
  const std::vector<Section> s{{0.0, 0.047, 0.030, 4.0},     {0.003, 0.050, 0.0325, 4.0},
                               {0.175, 0.050, 0.0325, 4.0},  {0.195, 0.030, 0.024, 3.0},
                               {0.205, 0.017, 0.017, 2.0},   {0.207, 0.019, 0.019, 2.0},
                               {0.225, 0.019, 0.019, 2.0}};
  TriangleMesh m = loft_bottle(s, ring_points(0.050, 0.0325));
  scale_mesh(kDetergentScale, &m);
  return m;
}

// Spray bottle, modelled below and scaled by kSprayScale: body 0.083 x 0.055, 0.157 high, shoulder
// to a neck of d 0.026 up to 0.185; a trigger head (0.092 long in x, 0.030 wide, 0.182..0.226) with
// its nozzle overhanging +x; a trigger lever below the nozzle. Three shells: the head and lever
// overlap the neck / head by a few mm.
constexpr double kSprayScale = 0.924;
TriangleMesh spray() {
  const std::vector<Section> s{{0.0, 0.042, 0.028, 4.0},     {0.003, 0.045, 0.030, 4.0},
                               {0.170, 0.045, 0.030, 4.0},   {0.188, 0.022, 0.018, 3.0},
                               {0.192, 0.014, 0.014, 2.0},   {0.200, 0.014, 0.014, 2.0}};
  TriangleMesh m = loft_bottle(s, ring_points(0.045, 0.030));
  const std::vector<Vector2d> head{{-0.025, 0.197}, {0.060, 0.197}, {0.075, 0.215},
                                   {0.075, 0.232},  {0.000, 0.245}, {-0.025, 0.238}};
  // Extrusion along y maps polygon (a, b) to (z, x): swap into that order.
  std::vector<Vector2d> head_zx;
  for (const auto& p : head) head_zx.emplace_back(p.y(), p.x());
  std::reverse(head_zx.begin(), head_zx.end());
  detail::add_extrusion(head_zx, 1, -0.016, 0.016, kEdge, &m);
  const std::vector<Vector2d> lever{{0.045, 0.199}, {0.058, 0.199}, {0.068, 0.165}, {0.058, 0.163}};
  std::vector<Vector2d> lever_zx;
  for (const auto& p : lever) lever_zx.emplace_back(p.y(), p.x());
  std::reverse(lever_zx.begin(), lever_zx.end());
  detail::add_extrusion(lever_zx, 1, -0.008, 0.008, kEdge, &m);
  scale_mesh(kSprayScale, &m);
  return m;
}

// Open vessel with a D-shaped side handle along +x: outer radius R, height h, wall w, floor tb; the
// handle tube (radius rt) leaves the wall radially at zc +- a and bulges out by `a` beyond x0.
struct Vessel {
  double R, h, w, tb, rt, zc, a, gap;
};

void add_handle(const Vessel& v, double max_edge, TriangleMesh* m) {
  const double x_in = v.R - v.w / 2;  // tube ends sit inside the wall
  const double x0 = v.R + v.gap;
  std::vector<Vector3d> path;
  const int n_stub = std::max(1, static_cast<int>(std::ceil((x0 - x_in) / max_edge)));
  for (int i = 0; i <= n_stub; ++i) path.emplace_back(x_in + (x0 - x_in) * i / n_stub, 0.0, v.zc + v.a);
  const int n_arc = std::max(8, static_cast<int>(std::ceil(kPi * v.a / max_edge)));
  for (int i = 1; i < n_arc; ++i) {
    const double t = kPi / 2 - kPi * i / n_arc;
    path.emplace_back(x0 + v.a * std::cos(t), 0.0, v.zc + v.a * std::sin(t));
  }
  for (int i = 0; i <= n_stub; ++i) path.emplace_back(x0 - (x0 - x_in) * i / n_stub, 0.0, v.zc - v.a);
  detail::add_tube(path, Vector3d::UnitY(), v.rt, max_edge, m);
}

TriangleMesh vessel(const Vessel& v) {
  TriangleMesh m;
  detail::add_revolution({{0, 0}, {v.R, 0}, {v.R, v.h}, {v.R - v.w, v.h}, {v.R - v.w, v.tb}, {0, v.tb}}, 0, 0,
                         kEdge, &m);
  add_handle(v, kEdge, &m);
  return m;
}

// Cup: d 0.077, h 0.086, wall 4 mm, floor 6 mm; handle tube r 5 mm between z 0.020 and 0.070.
constexpr Vessel kCup{0.0385, 0.086, 0.004, 0.006, 0.005, 0.045, 0.025, 0.008};
// Pitcher: d 0.105, h 0.162, wall 4 mm, floor 6 mm; handle tube r 8 mm between z 0.034 and 0.138.
constexpr Vessel kPitcher{0.0525, 0.162, 0.004, 0.006, 0.008, 0.086, 0.052, 0.012};

// Salad bowl: d 0.34 at the rim, h 0.16, flat foot d 0.18, wall 6 mm, floor 8 mm.
TriangleMesh salad_bowl() {
  const double R = 0.170, H = 0.160, rb = 0.090, w = 0.006, tb = 0.008;
  std::vector<Vector2d> profile{{0.0, 0.0}};
  const int n = 60;
  for (int i = 0; i <= n; ++i) {
    const double t = kPi / 2 * i / n;
    profile.emplace_back(rb + (R - rb) * std::sin(t), H * (1 - std::cos(t)));
  }
  for (int i = n; i >= 0; --i) {
    const double t = kPi / 2 * i / n;
    profile.emplace_back(rb - w + (R - rb) * std::sin(t), tb + (H - tb) * (1 - std::cos(t)));
  }
  profile.emplace_back(0.0, tb);
  TriangleMesh m;
  detail::add_revolution(profile, 0, 0, kBowlEdge, &m);
  return m;
}

const std::vector<std::string> kNames{"bread_box", "prismatic_box", "salt_can", "detergent",
                                      "spray",     "cup",           "pitcher",  "salad_bowl"};

}  // namespace

const std::vector<std::string>& paper_object_names() { return kNames; }

bool is_paper_object(const std::string& name) {
  return std::find(kNames.begin(), kNames.end(), name) != kNames.end();
}

PaperObject paper_object(const std::string& name) {
  PaperObject o;
  o.name = name;
  if (name == "bread_box") {
    o.mesh = bread_box();
    o.paper_baseline_candidates = 13440;
    o.paper_medial_candidates = 632;
    o.description = "bread box 0.108 x 0.080 x 0.165 m standing on its end, vertical sides 0.052 m, barrel-vaulted lid on +y";
  } else if (name == "prismatic_box") {
    o.mesh = prismatic_box();
    o.paper_baseline_candidates = 8512;
    o.paper_medial_candidates = 1344;
    o.description = "triangular-prism chocolates box (Toblerone-like), equilateral side 0.049 m, 0.245 m long";
  } else if (name == "salt_can") {
    o.mesh = salt_can();
    o.paper_baseline_candidates = 7904;
    o.paper_medial_candidates = 2144;
    o.description = "salt can, cylinder d 0.078 m, h 0.115 m, 2 mm chamfers";
  } else if (name == "detergent") {
    o.mesh = detergent();
    o.paper_baseline_candidates = 12672;
    o.paper_medial_candidates = 1996;
    o.description = "detergent bottle, rounded body 0.0975 x 0.063 x 0.171 m, neck d 0.033 m, cap to 0.219 m";
  } else if (name == "spray") {
    o.mesh = spray();
    o.paper_baseline_candidates = 11200;
    o.paper_medial_candidates = 1304;
    o.description = "spray bottle, body 0.083 x 0.055 x 0.157 m, neck d 0.026 m, trigger head 0.092 m long to 0.226 m, lever";
  } else if (name == "cup") {
    o.mesh = vessel(kCup);
    o.open = true;
    o.paper_baseline_candidates = 6688;
    o.paper_medial_candidates = 1428;
    o.description = "cup, open cylinder d 0.077 m, h 0.086 m, wall 4 mm, D handle (tube r 5 mm) on +x";
  } else if (name == "pitcher") {
    o.mesh = vessel(kPitcher);
    o.open = true;
    o.handle_d_back = {0.07, 0.08};
    const Vessel& v = kPitcher;
    o.handle_box_min = Vector3d(v.R - v.w, -v.rt, v.zc - v.a - v.rt);
    o.handle_box_max = Vector3d(v.R + v.gap + v.a + v.rt, v.rt, v.zc + v.a + v.rt);
    o.paper_baseline_candidates = 15504;
    o.paper_medial_candidates = 1124;
    o.description = "pitcher, open cylinder d 0.105 m, h 0.162 m, wall 4 mm, D handle (tube r 8 mm) on +x";
  } else if (name == "salad_bowl") {
    o.mesh = salad_bowl();
    o.open = true;
    o.resolution = 0.02;
    o.paper_baseline_candidates = 13648;
    o.paper_medial_candidates = 504;
    o.description = "salad bowl, open, d 0.34 m at the rim, h 0.16 m, foot d 0.18 m, wall 6 mm";
  } else {
    std::ostringstream msg;
    msg << "paper_object: unknown object '" << name << "'; known:";
    for (const auto& n : kNames) msg << ' ' << n;
    throw std::invalid_argument(msg.str());
  }
  if (name == "cup") {
    const Vessel& v = kCup;
    o.handle_box_min = Vector3d(v.R - v.w, -v.rt, v.zc - v.a - v.rt);
    o.handle_box_max = Vector3d(v.R + v.gap + v.a + v.rt, v.rt, v.zc + v.a + v.rt);
  }
  return o;
}

int count_baseline_rays(const TriangleMesh& mesh, double spacing, double margin) {
  if (mesh.empty()) throw std::invalid_argument("count_baseline_rays: empty mesh");
  if (!(spacing > 0.0) || !std::isfinite(spacing) || !(margin >= 0.0)) {
    std::ostringstream msg;
    msg << "count_baseline_rays: spacing must be positive (got " << spacing << ") and margin >= 0 (got "
        << margin << ")";
    throw std::invalid_argument(msg.str());
  }
  Vector3d lo = Vector3d::Constant(1e300), hi = Vector3d::Constant(-1e300);
  for (const auto& p : mesh.vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo -= Vector3d::Constant(margin);
  hi += Vector3d::Constant(margin);
  const Vector3d ext = hi - lo;
  const MeshQuery query(mesh);
  int hits = 0;
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    const long nu = static_cast<long>(ext[u] / spacing) + 1;
    const long nv = static_cast<long>(ext[v] / spacing) + 1;
    for (long i = 0; i < nu; ++i) {
      for (long j = 0; j < nv; ++j) {
        for (int side = 0; side < 2; ++side) {
          Vector3d o, d = Vector3d::Zero();
          o[u] = lo[u] + (ext[u] - (nu - 1) * spacing) / 2 + i * spacing;
          o[v] = lo[v] + (ext[v] - (nv - 1) * spacing) / 2 + j * spacing;
          o[a] = side == 0 ? lo[a] : hi[a];
          d[a] = side == 0 ? 1.0 : -1.0;
          if (query.first_hit(o, d, nullptr)) ++hits;
        }
      }
    }
  }
  return hits;
}

}  // namespace medial_grasp
