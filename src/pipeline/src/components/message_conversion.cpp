// Conversions between the project's C++ types and the generated DDS messages (issue 8).

#include "medial_grasp/pipeline/message_conversion.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <stdexcept>

#include <medial_grasp_interfaces/msg/GraspCandidates.h>
#include <medial_grasp_interfaces/msg/GraspResult.h>
#include <medial_grasp_interfaces/msg/Header.h>
#include <medial_grasp_interfaces/msg/MedialAxis.h>
#include <medial_grasp_interfaces/msg/ObjectRequest.h>
#include <medial_grasp_interfaces/msg/Octomap.h>
#include <medial_grasp_interfaces/msg/PlannerStatus.h>
#include <medial_grasp_interfaces/msg/SliceStructures.h>
#include <medial_grasp_interfaces/msg/SurfaceSamples.h>

#include "medial_grasp/sim/approach_convention.hpp"
#include "medial_grasp/interfaces/message_bounds.hpp"
#include "medial_grasp/perception/paper_objects.hpp"
#include "medial_grasp/pipeline/pipeline.hpp"

namespace medial_grasp {
namespace {

namespace msg = medial_grasp_interfaces::msg;

Status invalid(const std::string& message) { return Status(StatusCode::kInvalidInput, message); }

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

msg::Vector3 vec(const Eigen::Vector3d& v) {
  msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

Eigen::Vector3d vec(const msg::Vector3& m) { return Eigen::Vector3d(m.x(), m.y(), m.z()); }

msg::Pose pose(const PoseRecord& p) {
  msg::Pose m;
  m.position(vec(p.position));
  m.orientation().w(p.rotation.w());
  m.orientation().x(p.rotation.x());
  m.orientation().y(p.rotation.y());
  m.orientation().z(p.rotation.z());
  return m;
}

Status pose(const msg::Pose& m, const std::string& what, PoseRecord* p) {
  const Eigen::Vector3d position = vec(m.position());
  const Eigen::Quaterniond q(m.orientation().w(), m.orientation().x(), m.orientation().y(), m.orientation().z());
  if (!finite3(position) || !q.coeffs().allFinite()) return invalid(what + ": non-finite pose");
  if (std::abs(q.norm() - 1.0) > 1e-6) return invalid(what + ": quaternion of norm " + std::to_string(q.norm()));
  p->position = position;
  p->rotation = q;
  return Status();
}

// The number as text that parses back to the same double.
std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

bool parse_double(const std::string& text, double* v) {
  if (text.empty() || text.size() > 64) return false;
  char* end = nullptr;
  const double d = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(d)) return false;
  *v = d;
  return true;
}

bool parse_int(const std::string& text, long long lo, long long hi, long long* v) {
  if (text.empty() || text.size() > 24) return false;
  char* end = nullptr;
  const long long i = std::strtoll(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || i < lo || i > hi) return false;
  *v = i;
  return true;
}

bool parse_bool(const std::string& text, bool* v) {
  if (text == "true" || text == "1") *v = true;
  else if (text == "false" || text == "0") *v = false;
  else return false;
  return true;
}

// Printable ASCII without control characters: ids end up in file names and logs.
bool printable(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
}

template <std::size_t N>
void set_bounded(const std::string& value, const char* field, eprosima::fastrtps::fixed_string<N>* out) {
  if (value.size() > N) {
    throw std::invalid_argument(std::string(field) + ": '" + value.substr(0, 40) + "...' is longer than " +
                                std::to_string(N) + " characters");
  }
  *out = value;
}

// Structure class <-> SliceCluster STRUCTURE_* constant.
std::uint8_t structure_constant(SliceStructure s) {
  switch (s) {
    case SliceStructure::kCircle: return msg::SliceCluster_Constants::STRUCTURE_CIRCLE;
    case SliceStructure::kStarWithRing: return msg::SliceCluster_Constants::STRUCTURE_STAR_WITH_RING;
    case SliceStructure::kStar: return msg::SliceCluster_Constants::STRUCTURE_STAR;
    case SliceStructure::kPreferenceDirection: return msg::SliceCluster_Constants::STRUCTURE_PREFERENCE_DIRECTION;
    case SliceStructure::kSymmetryAxisElement: return msg::SliceCluster_Constants::STRUCTURE_SYMMETRY_AXIS_ELEMENT;
    case SliceStructure::kUnclassified: break;
  }
  return msg::SliceCluster_Constants::STRUCTURE_UNKNOWN;
}

bool structure_from_constant(std::uint8_t c, SliceStructure* s) {
  switch (c) {
    case msg::SliceCluster_Constants::STRUCTURE_UNKNOWN: *s = SliceStructure::kUnclassified; return true;
    case msg::SliceCluster_Constants::STRUCTURE_CIRCLE: *s = SliceStructure::kCircle; return true;
    case msg::SliceCluster_Constants::STRUCTURE_STAR_WITH_RING: *s = SliceStructure::kStarWithRing; return true;
    case msg::SliceCluster_Constants::STRUCTURE_STAR: *s = SliceStructure::kStar; return true;
    case msg::SliceCluster_Constants::STRUCTURE_PREFERENCE_DIRECTION: *s = SliceStructure::kPreferenceDirection; return true;
    case msg::SliceCluster_Constants::STRUCTURE_SYMMETRY_AXIS_ELEMENT: *s = SliceStructure::kSymmetryAxisElement; return true;
    default: return false;
  }
}

bool known_heuristic(std::uint8_t h) {
  switch (static_cast<Heuristic>(h)) {
    case Heuristic::kPreferenceDirection:
    case Heuristic::kStar:
    case Heuristic::kSymmetryAxis:
    case Heuristic::kCircle:
    case Heuristic::kTwoClusters:
    case Heuristic::kTopBottom:
    case Heuristic::kGrid:
    case Heuristic::kSurfaceNormal: return true;
  }
  return false;
}

// Appends xyz floats of `points` (at most `max_points`).
template <class Points>
void append_floats(const Points& points, std::size_t max_points, std::vector<float>* out) {
  const std::size_t n = std::min(points.size(), max_points);
  out->reserve(out->size() + 3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) out->push_back(static_cast<float>(points[i][k]));
  }
}

bool all_finite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}
bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

// ---- Header ------------------------------------------------------------------------------------

void header_to_message(const MessageHeader& header, msg::Header* out) {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now).count();
  out->stamp().sec(static_cast<std::int32_t>(ns / 1000000000));
  out->stamp().nanosec(static_cast<std::uint32_t>(ns % 1000000000));
  set_bounded(header.frame_id, "Header.frame_id", &out->frame_id());
  set_bounded(header.object_id, "Header.object_id", &out->object_id());
  set_bounded(header.request_id, "Header.request_id", &out->request_id());
  out->seq(header.seq);
}

Status header_from_message(const msg::Header& in, MessageHeader* out) {
  MessageHeader h;
  h.request_id = in.request_id().to_string();
  h.object_id = in.object_id().to_string();
  h.frame_id = in.frame_id().to_string();
  h.seq = in.seq();
  if (h.request_id.empty()) return invalid("Header.request_id: empty");
  if (!printable(h.request_id)) return invalid("Header.request_id: non-printable characters");
  if (!printable(h.object_id)) return invalid("Header.object_id: non-printable characters");
  *out = std::move(h);
  return Status();
}

// ---- ObjectRequest -----------------------------------------------------------------------------

Status request_to_message(const PlanRequest& request, msg::ObjectRequest* out) {
  const PlanOptions& o = request.options;
  if (!o.hand_urdf.empty()) return invalid("--hand: a hand file cannot travel in a request (built-in hands only)");
  if (o.top > 0) return invalid("--top: robust ranking is not available over DDS");
  if (o.time_budget_s > 0.0) return invalid("--time-budget: not available over DDS");
  Status s = validate_plan_options(o);
  if (!s.ok()) return s;
  msg::ObjectRequest m;
  try {
    header_to_message(request.header, &m.header());
    set_bounded(o.object, "ObjectRequest.source", &m.source());
    set_bounded(std::string(o.left_hand ? "armar3_left" : "armar3_right"), "ObjectRequest.hand", &m.hand());
    set_bounded(std::string(planner_kind_name(o.planner)), "ObjectRequest.planner", &m.planner());
  } catch (const std::invalid_argument& e) {
    return invalid(e.what());
  }
  if (is_paper_object(o.object)) {
    m.source_kind(msg::ObjectRequest_Constants::SOURCE_BUILTIN);
  } else if (request.has_inline_mesh) {
    m.source_kind(msg::ObjectRequest_Constants::SOURCE_MESH);
    const TriangleMesh& mesh = request.mesh;
    if (mesh.vertices.size() > dds::kMaxMeshVertices || mesh.faces.size() > dds::kMaxMeshTriangles) {
      return invalid("mesh of '" + o.object + "': " + std::to_string(mesh.vertices.size()) + " vertices, " +
                     std::to_string(mesh.faces.size()) + " triangles exceed the request bounds");
    }
    auto& v = m.mesh().vertices();
    v.reserve(3 * mesh.vertices.size());
    for (const auto& p : mesh.vertices) v.insert(v.end(), {p.x(), p.y(), p.z()});
    auto& t = m.mesh().triangles();
    t.reserve(3 * mesh.faces.size());
    for (const auto& f : mesh.faces) {
      for (int k = 0; k < 3; ++k) t.push_back(static_cast<std::uint32_t>(f[k]));
    }
  } else if (request.has_inline_octomap) {
    m.source_kind(msg::ObjectRequest_Constants::SOURCE_OCTOMAP);
    const OctomapBlob& map = request.octomap;
    if (map.data.size() > dds::kMaxOctomapBytes) {
      return invalid("OctoMap of '" + o.object + "': " + std::to_string(map.data.size()) + " bytes exceed the request bound");
    }
    m.octomap().binary(map.binary);
    try {
      set_bounded(map.id, "Octomap.id", &m.octomap().id());
    } catch (const std::invalid_argument& e) {
      return invalid(e.what());
    }
    m.octomap().resolution(map.resolution);
    m.octomap().data().assign(map.data.begin(), map.data.end());
  } else {
    m.source_kind(msg::ObjectRequest_Constants::SOURCE_PATH);
  }
  m.x_wo().orientation().w(1.0);
  m.support_normal_w().z(1.0);
  m.roi().valid(false);
  m.seed(static_cast<std::uint32_t>(o.seed & 0xffffffffu));

  std::vector<std::pair<std::string, std::string>> params;
  if (o.resolution) params.emplace_back("resolution", number(*o.resolution));
  params.emplace_back("unit_scale", number(o.unit_scale));
  params.emplace_back("up", o.up);
  params.emplace_back("jitter", o.jitter ? "true" : "false");
  params.emplace_back("opening", o.opening);
  params.emplace_back("k1", number(o.k1));
  params.emplace_back("k2", number(o.k2));
  params.emplace_back("k3", number(o.k3));
  if (o.d_thresh) params.emplace_back("d_thresh", number(*o.d_thresh));
  if (o.d_cut) params.emplace_back("d_cut", number(*o.d_cut));
  if (o.slice_spacing) params.emplace_back("slice_spacing", number(*o.slice_spacing));
  params.emplace_back("min_object_angle", number(o.min_object_angle));
  params.emplace_back("rest_against_thumb", o.rest_against_thumb ? "true" : "false");
  params.emplace_back("thumb_clearance", number(o.thumb_clearance));
  params.emplace_back("choose_thumb_side", o.choose_thumb_side ? "true" : "false");
  params.emplace_back("star_symmetry_over_adjacent_planes", o.star_symmetry_over_adjacent_planes ? "true" : "false");
  params.emplace_back("end_face_limit", o.end_face_limit ? "true" : "false");
  params.emplace_back("long_axis_slicing", o.long_axis_slicing ? "true" : "false");
  params.emplace_back("flat_top_grasps", o.flat_top_grasps ? "true" : "false");
  params.emplace_back("pinch_thin_objects", o.pinch_thin_objects ? "true" : "false");
  params.emplace_back("support_obstacle", o.support_obstacle ? "true" : "false");
  params.emplace_back("support_lift", number(o.support_lift));
  if (!o.d_back.empty()) {
    std::string list;
    for (double d : o.d_back) list += (list.empty() ? "" : ",") + number(d);
    params.emplace_back("d_back", list);
  }
  params.emplace_back("rolls", std::to_string(o.rolls));
  if (o.baseline_spacing) params.emplace_back("baseline_spacing", number(*o.baseline_spacing));
  params.emplace_back("friction", number(o.friction));
  params.emplace_back("cone_edges", std::to_string(o.cone_edges));
  params.emplace_back("approach_axis", approach_convention_name(o.approach_axis));
  params.emplace_back("map_smoothing", std::to_string(o.map_smoothing));
  params.emplace_back("robust_samples", std::to_string(o.robust_samples));
  params.emplace_back("seed", std::to_string(o.seed));
  for (const std::string& w : request.warnings) params.emplace_back("object_warning", w);
  if (params.size() > dds::kMaxParameters) return invalid("request: too many parameters (loader warnings)");
  try {
    for (const auto& [name, value] : params) {
      msg::Parameter p;
      set_bounded(name, "Parameter.name", &p.name());
      set_bounded(value.size() > 1024 ? value.substr(0, 1024) : value, "Parameter.value", &p.value());
      m.parameters().push_back(p);
    }
  } catch (const std::invalid_argument& e) {
    return invalid(e.what());
  }
  *out = std::move(m);
  return Status();
}

Status request_from_message(const msg::ObjectRequest& in, PlanRequest* out) {
  PlanRequest r;
  Status s = header_from_message(in.header(), &r.header);
  if (!s.ok()) return Status(s.code(), "ObjectRequest: " + s.message());
  const std::string where = "ObjectRequest '" + r.header.request_id + "': ";
  PlanOptions& o = r.options;
  o.object = in.source().to_string();
  if (o.object.empty()) return invalid(where + "source: empty");
  switch (in.source_kind()) {
    case msg::ObjectRequest_Constants::SOURCE_BUILTIN:
      if (!is_paper_object(o.object)) return invalid(where + "source: '" + o.object + "' is not a built-in object");
      break;
    case msg::ObjectRequest_Constants::SOURCE_PATH: break;
    case msg::ObjectRequest_Constants::SOURCE_MESH: {
      const auto& v = in.mesh().vertices();
      const auto& t = in.mesh().triangles();
      if (v.size() % 3 != 0 || t.size() % 3 != 0) return invalid(where + "mesh: lengths not multiples of 3");
      if (v.size() > 3 * dds::kMaxMeshVertices || t.size() > 3 * dds::kMaxMeshTriangles) {
        return invalid(where + "mesh: larger than the bounds");
      }
      if (t.empty()) return invalid(where + "mesh: no triangle");
      if (!all_finite(v)) return invalid(where + "mesh: non-finite vertex coordinate");
      const std::size_t nv = v.size() / 3;
      r.mesh.vertices.resize(nv);
      for (std::size_t i = 0; i < nv; ++i) r.mesh.vertices[i] = Eigen::Vector3d(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
      r.mesh.faces.resize(t.size() / 3);
      for (std::size_t i = 0; i < r.mesh.faces.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t idx = t[3 * i + k];
          if (idx >= nv) return invalid(where + "mesh: triangle " + std::to_string(i) + " refers to vertex " + std::to_string(idx) + " of " + std::to_string(nv));
          r.mesh.faces[i][k] = static_cast<int>(idx);
        }
      }
      r.has_inline_mesh = true;
      break;
    }
    case msg::ObjectRequest_Constants::SOURCE_OCTOMAP: {
      const auto& map = in.octomap();
      if (map.data().empty()) return invalid(where + "octomap: no data");
      if (map.data().size() > dds::kMaxOctomapBytes) return invalid(where + "octomap: data larger than the bound");
      if (!std::isfinite(map.resolution()) || !(map.resolution() > 0.0)) {
        return invalid(where + "octomap: resolution " + std::to_string(map.resolution()) + " is not positive");
      }
      r.octomap.id = map.id().to_string();
      if (r.octomap.id.empty() || !printable(r.octomap.id)) return invalid(where + "octomap: empty or non-printable id");
      r.octomap.binary = map.binary();
      r.octomap.resolution = map.resolution();
      r.octomap.data.assign(reinterpret_cast<const char*>(map.data().data()), map.data().size());
      r.has_inline_octomap = true;
      break;
    }
    default:
      return invalid(where + "source_kind " + std::to_string(in.source_kind()) + " is unknown");
  }
  const std::string hand = in.hand().to_string();
  if (hand == "armar3_left") o.left_hand = true;
  else if (hand != "armar3_right" && !hand.empty()) return invalid(where + "hand: unknown hand '" + hand + "'");
  const std::string planner = in.planner().to_string();
  if (!planner.empty() && !parse_planner_kind(planner, &o.planner)) return invalid(where + "planner: unknown planner '" + planner + "'");
  o.seed = in.seed();
  if (in.parameters().size() > dds::kMaxParameters) return invalid(where + "too many parameters");
  o.d_back.clear();
  for (const msg::Parameter& p : in.parameters()) {
    const std::string name = p.name().to_string();
    const std::string value = p.value().to_string();
    const std::string bad = where + "parameter " + name + ": bad value '" + value.substr(0, 64) + "'";
    double d = 0.0;
    long long i = 0;
    auto dbl = [&](double* field) { return parse_double(value, field); };
    auto opt = [&](std::optional<double>* field) {
      if (!parse_double(value, &d)) return false;
      *field = d;
      return true;
    };
    bool ok = true;
    if (name == "resolution") ok = opt(&o.resolution);
    else if (name == "unit_scale") ok = dbl(&o.unit_scale);
    else if (name == "up") o.up = value;
    else if (name == "jitter") ok = parse_bool(value, &o.jitter);
    else if (name == "opening") o.opening = value;
    else if (name == "k1") ok = dbl(&o.k1);
    else if (name == "k2") ok = dbl(&o.k2);
    else if (name == "k3") ok = dbl(&o.k3);
    else if (name == "d_thresh") ok = opt(&o.d_thresh);
    else if (name == "d_cut") ok = opt(&o.d_cut);
    else if (name == "slice_spacing") ok = opt(&o.slice_spacing);
    else if (name == "min_object_angle") ok = dbl(&o.min_object_angle);
    else if (name == "rest_against_thumb") ok = parse_bool(value, &o.rest_against_thumb);
    else if (name == "thumb_clearance") ok = dbl(&o.thumb_clearance);
    else if (name == "choose_thumb_side") ok = parse_bool(value, &o.choose_thumb_side);
    else if (name == "star_symmetry_over_adjacent_planes") ok = parse_bool(value, &o.star_symmetry_over_adjacent_planes);
    else if (name == "end_face_limit") ok = parse_bool(value, &o.end_face_limit);
    else if (name == "long_axis_slicing") ok = parse_bool(value, &o.long_axis_slicing);
    else if (name == "flat_top_grasps") ok = parse_bool(value, &o.flat_top_grasps);
    else if (name == "pinch_thin_objects") ok = parse_bool(value, &o.pinch_thin_objects);
    else if (name == "support_obstacle") ok = parse_bool(value, &o.support_obstacle);
    else if (name == "support_lift") ok = dbl(&o.support_lift);
    else if (name == "baseline_spacing") ok = opt(&o.baseline_spacing);
    else if (name == "friction") ok = dbl(&o.friction);
    else if (name == "approach_axis") ok = parse_approach_convention(value, &o.approach_axis);
    else if (name == "rolls") { ok = parse_int(value, 1, 360, &i); o.rolls = static_cast<int>(i); }
    else if (name == "map_smoothing") { ok = parse_int(value, 0, 1000, &i); o.map_smoothing = static_cast<int>(i); }
    else if (name == "cone_edges") { ok = parse_int(value, 3, 64, &i); o.cone_edges = static_cast<int>(i); }
    else if (name == "robust_samples") { ok = parse_int(value, 0, 10000, &i); o.robust_samples = static_cast<int>(i); }
    else if (name == "seed") {
      char* end = nullptr;
      const unsigned long long u = std::strtoull(value.c_str(), &end, 10);
      ok = !value.empty() && value[0] != '-' && end == value.c_str() + value.size();
      if (ok) o.seed = u;
    } else if (name == "d_back") {
      std::size_t start = 0;
      while (ok && start <= value.size()) {
        const std::size_t comma = value.find(',', start);
        const std::string item = value.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        ok = parse_double(item, &d) && o.d_back.size() < 64;
        if (ok) o.d_back.push_back(d);
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    } else if (name == "object_warning") {
      r.warnings.push_back(value);
    } else {
      return invalid(where + "unknown parameter '" + name.substr(0, 64) + "'");
    }
    if (!ok) return invalid(bad);
  }
  o.jobs = 1;
  s = validate_plan_options(o);
  if (!s.ok()) return invalid(where + s.message());
  *out = std::move(r);
  return Status();
}

// ---- SurfaceSamples ----------------------------------------------------------------------------

Status samples_to_message(const SurfaceSamples& samples, const MessageHeader& header, msg::SurfaceSamples* out) {
  if (samples.points.size() > dds::kMaxSurfacePoints) {
    return invalid("SurfaceSamples: " + std::to_string(samples.points.size()) + " points exceed the bound");
  }
  if (samples.normals.size() != samples.points.size()) throw std::invalid_argument("samples_to_message: normals and points differ");
  msg::SurfaceSamples m;
  header_to_message(header, &m.header());
  auto& p = m.points();
  auto& n = m.normals();
  p.reserve(3 * samples.points.size());
  n.reserve(3 * samples.points.size());
  for (std::size_t i = 0; i < samples.points.size(); ++i) {
    p.insert(p.end(), {samples.points[i].x(), samples.points[i].y(), samples.points[i].z()});
    n.insert(n.end(), {samples.normals[i].x(), samples.normals[i].y(), samples.normals[i].z()});
  }
  m.resolution(samples.resolution);
  m.bbox_min(vec(samples.bbox_min));
  m.bbox_max(vec(samples.bbox_max));
  m.center_of_mass(vec(samples.center_of_mass));
  m.center_of_mass_kind(samples.center_of_mass_kind == CenterOfMassKind::kSolid ? msg::SurfaceSamples_Constants::COM_SOLID
                                                                                : msg::SurfaceSamples_Constants::COM_SURFACE);
  m.max_radius(samples.max_radius);
  *out = std::move(m);
  return Status();
}

Status samples_from_message(const msg::SurfaceSamples& in, MessageHeader* header, SurfaceSamples* out) {
  MessageHeader h;
  Status s = header_from_message(in.header(), &h);
  if (!s.ok()) return Status(s.code(), "SurfaceSamples: " + s.message());
  const std::string where = "SurfaceSamples of request '" + h.request_id + "': ";
  const auto& p = in.points();
  const auto& n = in.normals();
  if (p.size() % 3 != 0 || n.size() != p.size()) {
    return invalid(where + std::to_string(p.size()) + " point and " + std::to_string(n.size()) + " normal values");
  }
  if (p.size() > 3 * dds::kMaxSurfacePoints) return invalid(where + "more points than the bound");
  if (!all_finite(p) || !all_finite(n)) return invalid(where + "non-finite point or normal");
  if (!(std::isfinite(in.resolution()) && in.resolution() > 0.0)) return invalid(where + "resolution must be positive");
  SurfaceSamples r;
  r.bbox_min = vec(in.bbox_min());
  r.bbox_max = vec(in.bbox_max());
  r.center_of_mass = vec(in.center_of_mass());
  if (!finite3(r.bbox_min) || !finite3(r.bbox_max) || !finite3(r.center_of_mass)) return invalid(where + "non-finite bbox or centre of mass");
  if ((r.bbox_min.array() > r.bbox_max.array()).any()) return invalid(where + "bbox_min exceeds bbox_max");
  if (in.center_of_mass_kind() == msg::SurfaceSamples_Constants::COM_SOLID) r.center_of_mass_kind = CenterOfMassKind::kSolid;
  else if (in.center_of_mass_kind() == msg::SurfaceSamples_Constants::COM_SURFACE) r.center_of_mass_kind = CenterOfMassKind::kSurface;
  else return invalid(where + "center_of_mass_kind " + std::to_string(in.center_of_mass_kind()) + " is unknown");
  if (!(std::isfinite(in.max_radius()) && in.max_radius() >= 0.0)) return invalid(where + "max_radius must be finite and non-negative");
  r.resolution = in.resolution();
  r.max_radius = in.max_radius();
  const std::size_t count = p.size() / 3;
  r.points.resize(count);
  r.normals.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    r.points[i] = Eigen::Vector3d(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    r.normals[i] = Eigen::Vector3d(n[3 * i], n[3 * i + 1], n[3 * i + 2]);
  }
  *header = std::move(h);
  *out = std::move(r);
  return Status();
}

// ---- MedialAxis --------------------------------------------------------------------------------

Status medial_axis_to_message(const MedialAxis& axis, const MessageHeader& header, msg::MedialAxis* out) {
  if (axis.size() > dds::kMaxMedialBalls) return invalid("MedialAxis: " + std::to_string(axis.size()) + " balls exceed the bound");
  msg::MedialAxis m;
  header_to_message(header, &m.header());
  append_floats(axis.centers, axis.size(), &m.centers());
  for (double r : axis.radii) m.radii().push_back(static_cast<float>(r));
  for (double a : axis.object_angles) m.object_angles().push_back(static_cast<float>(a));
  *out = std::move(m);
  return Status();
}

Status medial_axis_from_message(const msg::MedialAxis& in, MessageHeader* header, MedialAxis* out) {
  MessageHeader h;
  Status s = header_from_message(in.header(), &h);
  if (!s.ok()) return Status(s.code(), "MedialAxis: " + s.message());
  const std::string where = "MedialAxis of request '" + h.request_id + "': ";
  const std::size_t n = in.radii().size();
  if (in.centers().size() != 3 * n) return invalid(where + std::to_string(in.centers().size()) + " centre values for " + std::to_string(n) + " radii");
  if (!in.object_angles().empty() && in.object_angles().size() != n) return invalid(where + "object angles and radii differ in number");
  if (n > dds::kMaxMedialBalls) return invalid(where + "more balls than the bound");
  if (!all_finite(in.centers()) || !all_finite(in.radii()) || !all_finite(in.object_angles())) return invalid(where + "non-finite value");
  MedialAxis a;
  a.centers.resize(n);
  a.radii.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (in.radii()[i] < 0.0f) return invalid(where + "negative radius at ball " + std::to_string(i));
    a.centers[i] = Eigen::Vector3d(in.centers()[3 * i], in.centers()[3 * i + 1], in.centers()[3 * i + 2]);
    a.radii[i] = in.radii()[i];
  }
  for (float x : in.object_angles()) a.object_angles.push_back(x);
  *header = std::move(h);
  *out = std::move(a);
  return Status();
}

// ---- SliceStructures ---------------------------------------------------------------------------

Status slices_to_message(const SliceAnalysis& analysis, const MessageHeader& header, msg::SliceStructures* out) {
  if (analysis.slices.size() > dds::kMaxSlicePlanes) {
    return invalid("SliceStructures: " + std::to_string(analysis.slices.size()) + " slices exceed the bound of " +
                   std::to_string(dds::kMaxSlicePlanes));
  }
  msg::SliceStructures m;
  header_to_message(header, &m.header());
  const SliceFrame& frame = analysis.frame;
  for (const Slice& slice : analysis.slices) {
    if (slice.clusters.size() > dds::kMaxClustersPerPlane) {
      return invalid("SliceStructures: slice " + std::to_string(slice.index) + " has " +
                     std::to_string(slice.clusters.size()) + " clusters, more than the bound");
    }
    msg::SlicePlane plane;
    plane.index(static_cast<std::uint32_t>(std::max(0, slice.index)));
    plane.normal_o(vec(frame.axis));
    plane.offset(frame.offset + frame.spacing * slice.index);
    for (const Cluster& c : slice.clusters) {
      msg::SliceCluster mc;
      mc.structure(structure_constant(c.structure));
      mc.cog(vec(frame.to_object(c.cog, slice.index)));
      mc.point_count(static_cast<std::uint32_t>(c.points.size()));
      std::vector<Eigen::Vector3d> pts;
      for (const auto& q : c.branching_vertices) pts.push_back(frame.to_object(q, slice.index));
      append_floats(pts, dds::kMaxBranchingVertices, &mc.branching_vertices());
      pts.clear();
      for (int k : c.end_vertices) pts.push_back(frame.to_object(c.points[k], slice.index));
      append_floats(pts, dds::kMaxEndVertices, &mc.end_vertices());
      pts.clear();
      for (int k : c.hull) pts.push_back(frame.to_object(c.points[k], slice.index));
      append_floats(pts, dds::kMaxHullVertices, &mc.hull());
      mc.hull_volume(c.hull_area);
      mc.d_min(c.d_min_cog);
      plane.clusters().push_back(std::move(mc));
    }
    m.planes().push_back(std::move(plane));
  }
  *out = std::move(m);
  return Status();
}

Status slices_from_message(const msg::SliceStructures& in, MessageHeader* header, SliceSummary* out) {
  MessageHeader h;
  Status s = header_from_message(in.header(), &h);
  if (!s.ok()) return Status(s.code(), "SliceStructures: " + s.message());
  const std::string where = "SliceStructures of request '" + h.request_id + "': ";
  if (in.planes().size() > dds::kMaxSlicePlanes) return invalid(where + "more planes than the bound");
  SliceSummary r;
  r.slices = static_cast<std::int64_t>(in.planes().size());
  for (const msg::SlicePlane& plane : in.planes()) {
    if (plane.clusters().size() > dds::kMaxClustersPerPlane) return invalid(where + "more clusters than the bound");
    if (!std::isfinite(plane.offset()) || !finite3(vec(plane.normal_o()))) return invalid(where + "non-finite plane");
    for (const msg::SliceCluster& c : plane.clusters()) {
      SliceStructure structure;
      if (!structure_from_constant(c.structure(), &structure)) {
        return invalid(where + "structure " + std::to_string(c.structure()) + " is unknown");
      }
      if (c.branching_vertices().size() % 3 != 0 || c.end_vertices().size() % 3 != 0 || c.hull().size() % 3 != 0) {
        return invalid(where + "vertex lists not multiples of 3");
      }
      if (!finite3(vec(c.cog())) || !all_finite(c.branching_vertices()) || !all_finite(c.end_vertices()) ||
          !all_finite(c.hull()) || !std::isfinite(c.hull_volume()) || !std::isfinite(c.d_min())) {
        return invalid(where + "non-finite cluster value");
      }
      ++r.clusters[slice_structure_name(structure)];
    }
  }
  *header = std::move(h);
  *out = std::move(r);
  return Status();
}

// ---- GraspCandidates ---------------------------------------------------------------------------

Status candidates_to_message(const CandidateList& list, const MessageHeader& header, msg::GraspCandidates* out) {
  if (list.candidates.size() > dds::kMaxCandidates) {
    return invalid("GraspCandidates: " + std::to_string(list.candidates.size()) + " candidates exceed the bound");
  }
  msg::GraspCandidates m;
  header_to_message(header, &m.header());
  m.candidates().reserve(list.candidates.size());
  try {
    for (const GraspCandidate& c : list.candidates) {
      if (c.clusters.size() > 16) return invalid("GraspCandidates: candidate " + std::to_string(c.id) + " has more than 16 clusters");
      msg::GraspCandidate mc;
      mc.candidate_id(c.id);
      mc.approach(vec(c.approach_O));
      mc.target(vec(c.target_O));
      mc.roll(c.roll);
      set_bounded(c.preshape, "GraspCandidate.preshape", &mc.preshape());
      mc.d_back(c.d_back);
      mc.heuristic(static_cast<std::uint8_t>(c.heuristic));
      mc.slice(c.slice);
      for (int k : c.clusters) mc.clusters().push_back(k);
      m.candidates().push_back(std::move(mc));
    }
  } catch (const std::invalid_argument& e) {
    return invalid(e.what());
  }
  m.generated(static_cast<std::uint32_t>(std::min<std::uint64_t>(list.generated, 0xffffffffu)));
  m.filtered_by_size(static_cast<std::uint32_t>(std::min<std::uint64_t>(list.filtered_by_size, 0xffffffffu)));
  *out = std::move(m);
  return Status();
}

Status candidates_from_message(const msg::GraspCandidates& in, MessageHeader* header, CandidateList* out) {
  MessageHeader h;
  Status s = header_from_message(in.header(), &h);
  if (!s.ok()) return Status(s.code(), "GraspCandidates: " + s.message());
  const std::string where = "GraspCandidates of request '" + h.request_id + "': ";
  if (in.candidates().size() > dds::kMaxCandidates) return invalid(where + "more candidates than the bound");
  if (in.filtered_by_size() > in.generated()) return invalid(where + "filtered_by_size exceeds generated");
  CandidateList r;
  r.generated = in.generated();
  r.filtered_by_size = in.filtered_by_size();
  r.candidates.reserve(in.candidates().size());
  for (std::size_t i = 0; i < in.candidates().size(); ++i) {
    const msg::GraspCandidate& mc = in.candidates()[i];
    const std::string c_where = where + "candidate " + std::to_string(i) + ": ";
    if (mc.candidate_id() != i) return invalid(c_where + "id " + std::to_string(mc.candidate_id()) + " (ids must be dense)");
    GraspCandidate c;
    c.id = mc.candidate_id();
    c.approach_O = vec(mc.approach());
    c.target_O = vec(mc.target());
    if (!finite3(c.approach_O) || !(c.approach_O.norm() > 1e-9)) return invalid(c_where + "approach must be finite and non-zero");
    if (!finite3(c.target_O)) return invalid(c_where + "non-finite target");
    if (!std::isfinite(mc.roll())) return invalid(c_where + "non-finite roll");
    if (!(std::isfinite(mc.d_back()) && mc.d_back() >= 0.0 && mc.d_back() < 1.0)) return invalid(c_where + "d_back outside [0, 1) m");
    if (!known_heuristic(mc.heuristic())) return invalid(c_where + "heuristic " + std::to_string(mc.heuristic()) + " is unknown");
    c.roll = mc.roll();
    c.preshape = mc.preshape().to_string();
    if (c.preshape.empty() || !printable(c.preshape)) return invalid(c_where + "bad preshape");
    c.d_back = mc.d_back();
    c.heuristic = static_cast<Heuristic>(mc.heuristic());
    c.slice = mc.slice();
    if (mc.clusters().size() > 16) return invalid(c_where + "more than 16 clusters");
    c.clusters.assign(mc.clusters().begin(), mc.clusters().end());
    r.candidates.push_back(std::move(c));
  }
  *header = std::move(h);
  *out = std::move(r);
  return Status();
}

// ---- GraspResult -------------------------------------------------------------------------------

Status grasp_result_to_message(std::uint32_t candidate_id, const GraspRecord& g, msg::GraspResult* out) {
  if (g.contacts.size() > dds::kMaxContacts || g.joints.size() > dds::kMaxJoints) {
    return invalid("GraspResult of candidate " + std::to_string(candidate_id) + ": more contacts or joints than the bounds");
  }
  msg::GraspResult m;
  m.candidate_id(candidate_id);
  m.status(static_cast<std::uint8_t>(StatusCode::kOk));
  m.force_closure(g.force_closure);
  m.epsilon(g.epsilon);
  m.volume(g.volume);
  try {
    for (const ContactRecord& c : g.contacts) {
      msg::Contact mc;
      mc.position(vec(c.position));
      mc.normal(vec(c.normal));
      set_bounded(c.link, "Contact.link", &mc.link());
      m.contacts().push_back(std::move(mc));
    }
  } catch (const std::invalid_argument& e) {
    return invalid(e.what());
  }
  m.x_oh(pose(g.hand_pose));
  for (const auto& [name, value] : g.joints) {
    m.joint_names().push_back(name);
    m.joint_values().push_back(value);
  }
  m.x_oh_pregrasp(pose(g.pregrasp_pose));
  m.touches_support(g.touches_support);
  m.epsilon_linf(g.epsilon_linf);
  *out = std::move(m);
  return Status();
}

Status grasp_result_from_message(const msg::GraspResult& in, std::uint32_t* candidate_id, GraspRecord* record) {
  const std::string where = "GraspResult of candidate " + std::to_string(in.candidate_id()) + ": ";
  if (in.status() != static_cast<std::uint8_t>(StatusCode::kOk)) {
    return Status(StatusCode::kInternal, where + "evaluation failed: " + in.diagnostic().to_string());
  }
  if (!std::isfinite(in.epsilon()) || !std::isfinite(in.volume()) || !std::isfinite(in.epsilon_linf())) {
    return invalid(where + "non-finite quality");
  }
  if (in.contacts().size() > dds::kMaxContacts) return invalid(where + "more contacts than the bound");
  if (in.joint_names().size() != in.joint_values().size() || in.joint_names().size() > dds::kMaxJoints) {
    return invalid(where + std::to_string(in.joint_names().size()) + " joint names for " +
                   std::to_string(in.joint_values().size()) + " values");
  }
  GraspRecord g;
  Status s = pose(in.x_oh(), where + "x_oh", &g.hand_pose);
  if (!s.ok()) return s;
  s = pose(in.x_oh_pregrasp(), where + "x_oh_pregrasp", &g.pregrasp_pose);
  if (!s.ok()) return s;
  for (const msg::Contact& mc : in.contacts()) {
    ContactRecord c;
    c.position = vec(mc.position());
    c.normal = vec(mc.normal());
    if (!finite3(c.position) || !finite3(c.normal) || std::abs(c.normal.norm() - 1.0) > 1e-6) {
      return invalid(where + "bad contact position or normal");
    }
    c.link = mc.link().to_string();
    g.contacts.push_back(std::move(c));
  }
  for (std::size_t j = 0; j < in.joint_names().size(); ++j) {
    const double v = in.joint_values()[j];
    if (!std::isfinite(v)) return invalid(where + "non-finite joint value");
    if (in.joint_names()[j].size() > 256 || !g.joints.emplace(in.joint_names()[j], v).second) {
      return invalid(where + "bad or repeated joint name");
    }
  }
  record->hand_pose = g.hand_pose;
  record->pregrasp_pose = g.pregrasp_pose;
  record->joints = std::move(g.joints);
  record->touches_support = in.touches_support();
  record->contacts = std::move(g.contacts);
  record->force_closure = in.force_closure();
  record->epsilon = in.epsilon();
  record->epsilon_linf = in.epsilon_linf();
  record->volume = in.volume();
  *candidate_id = in.candidate_id();
  return Status();
}

// ---- PlannerStatus -----------------------------------------------------------------------------

void status_to_message(const PlannerStatusInfo& info, msg::PlannerStatus* out) {
  msg::PlannerStatus m;
  header_to_message(info.header, &m.header());
  m.state(static_cast<std::uint8_t>(info.state));
  m.stage(info.stage.size() > 64 ? info.stage.substr(0, 64) : info.stage);
  m.progress(info.progress);
  m.candidates_generated(info.candidates_generated);
  m.candidates_evaluated(info.candidates_evaluated);
  for (std::size_t i = 0; i < info.errors.size() && i < dds::kMaxErrors; ++i) m.errors().push_back(info.errors[i]);
  *out = std::move(m);
}

Status status_from_message(const msg::PlannerStatus& in, PlannerStatusInfo* out) {
  PlannerStatusInfo r;
  Status s = header_from_message(in.header(), &r.header);
  if (!s.ok()) return Status(s.code(), "PlannerStatus: " + s.message());
  if (in.state() > static_cast<std::uint8_t>(PlannerState::kCancelled)) return invalid("PlannerStatus: unknown state " + std::to_string(in.state()));
  if (!(in.progress() >= 0.0f && in.progress() <= 1.0f)) return invalid("PlannerStatus: progress outside [0, 1]");
  if (in.errors().size() > dds::kMaxErrors) return invalid("PlannerStatus: more errors than the bound");
  r.state = static_cast<PlannerState>(in.state());
  r.stage = in.stage().to_string();
  r.progress = in.progress();
  r.candidates_generated = in.candidates_generated();
  r.candidates_evaluated = in.candidates_evaluated();
  r.errors = in.errors();
  *out = std::move(r);
  return Status();
}

}  // namespace medial_grasp
