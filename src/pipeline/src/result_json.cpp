#include "medial_grasp/pipeline/result_json.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "medial_grasp/pipeline/atomic_file.hpp"
#include "medial_grasp/sim/approach_convention.hpp"

namespace medial_grasp {
namespace {

using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// Writer

double finite(double value, const char* what) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string("result field '") + what + "' is not finite: " +
                                std::to_string(value));
  }
  return value;
}

Json vec3(const Eigen::Vector3d& v, const char* what) {
  return Json::array({finite(v.x(), what), finite(v.y(), what), finite(v.z(), what)});
}

Json pose_json(const PoseRecord& pose) {
  const Eigen::Quaterniond& q = pose.rotation;
  return Json{{"position", vec3(pose.position, "pose.position")},
              {"quaternion_wxyz", Json::array({finite(q.w(), "quaternion"), finite(q.x(), "quaternion"),
                                              finite(q.y(), "quaternion"), finite(q.z(), "quaternion")})}};
}

Json grasp_json(const GraspRecord& g) {
  Json joints = Json::object();
  for (const auto& [name, q] : g.joints) joints[name] = finite(q, "joints");
  Json contacts = Json::array();
  for (const ContactRecord& c : g.contacts) {
    contacts.push_back(Json{{"position", vec3(c.position, "contact.position")},
                            {"normal", vec3(c.normal, "contact.normal")},
                            {"link", c.link}});
  }
  Json robust = nullptr;
  if (g.robust) {
    robust = Json{{"fc_rate", finite(g.robust->fc_rate, "robust.fc_rate")},
                  {"epsilon_mean", finite(g.robust->epsilon_mean, "robust.epsilon_mean")}};
  }
  return Json{{"id", g.id},
              {"heuristic", g.heuristic},
              {"approach", vec3(g.approach, "approach")},
              {"target", vec3(g.target, "target")},
              {"roll", finite(g.roll, "roll")},
              {"preshape", g.preshape},
              {"d_back", finite(g.d_back, "d_back")},
              {"hand_pose", pose_json(g.hand_pose)},
              {"pregrasp_pose", pose_json(g.pregrasp_pose)},
              {"joints", joints},
              {"touches_support", g.touches_support},
              {"contacts", contacts},
              {"force_closure", g.force_closure},
              {"epsilon", finite(g.epsilon, "epsilon")},
              {"epsilon_linf", finite(g.epsilon_linf, "epsilon_linf")},
              {"volume", finite(g.volume, "volume")},
              {"robust", robust},
              {"time_ms", finite(g.time_ms, "time_ms")}};
}

Json points_json(const std::vector<Eigen::Vector3d>& points, const char* what) {
  Json out = Json::array();
  for (const auto& p : points) out.push_back(vec3(p, what));
  return out;
}

Json hand_geometry_json(const HandGeometryRecord& hand) {
  Json links = Json::array();
  for (const HandLinkRecord& l : hand.links) {
    Json shapes = Json::array();
    for (const HandShapeRecord& sh : l.shapes) {
      shapes.push_back(Json{{"kind", sh.kind}, {"size", vec3(sh.size, "geometry.hand.size")}, {"pose", pose_json(sh.pose)}});
    }
    links.push_back(Json{{"name", l.name}, {"shapes", shapes}});
  }
  Json joints = Json::array();
  for (const HandJointRecord& j : hand.joints) {
    joints.push_back(Json{{"name", j.name},
                          {"type", j.type},
                          {"parent", j.parent_link},
                          {"child", j.child_link},
                          {"origin", pose_json(j.origin)},
                          {"axis", vec3(j.axis, "geometry.hand.axis")}});
  }
  return Json{{"links", links}, {"joints", joints}};
}

Json geometry_json(const GeometryRecord& geo) {
  Json faces = Json::array();
  for (const auto& f : geo.faces) faces.push_back(Json::array({f[0], f[1], f[2]}));
  Json radii = Json::array();
  for (double r : geo.medial_radii) radii.push_back(finite(r, "geometry.medial.radii"));
  Json slices = Json::array();
  for (const SliceRecord& s : geo.slices) {
    Json clusters = Json::array();
    for (const SliceClusterRecord& c : s.clusters) {
      Json edges = Json::array();
      for (const auto& e : c.mst_edges) edges.push_back(Json::array({e[0], e[1]}));
      clusters.push_back(Json{{"structure", c.structure},
                              {"points", points_json(c.points, "geometry.slices.points")},
                              {"mst_edges", edges}});
    }
    slices.push_back(Json{{"height", finite(s.height, "geometry.slices.height")}, {"clusters", clusters}});
  }
  Json out{{"mesh", Json{{"vertices", points_json(geo.vertices, "geometry.mesh.vertices")}, {"faces", faces}}},
           {"samples", Json{{"points", points_json(geo.sample_points, "geometry.samples.points")},
                            {"normals", points_json(geo.sample_normals, "geometry.samples.normals")}}},
           {"medial", Json{{"centers", points_json(geo.medial_centers, "geometry.medial.centers")},
                           {"radii", radii}}},
           {"slices", slices}};
  if (!geo.hand.empty()) out["hand"] = hand_geometry_json(geo.hand);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Reader: every accessor checks presence and type and throws Invalid with the JSON path.

struct Invalid : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const Json& member(const Json& obj, const std::string& key, const std::string& path) {
  if (!obj.is_object()) throw Invalid(path + ": expected an object");
  auto it = obj.find(key);
  if (it == obj.end()) throw Invalid(path + ": missing key '" + key + "'");
  return *it;
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

double get_number(const Json& obj, const std::string& key, const std::string& path) {
  const Json& v = member(obj, key, path);
  if (!v.is_number()) throw Invalid(join(path, key) + ": expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw Invalid(join(path, key) + ": not finite");
  return d;
}

std::int64_t get_count(const Json& obj, const std::string& key, const std::string& path) {
  const Json& v = member(obj, key, path);
  if (!v.is_number_integer() || v.get<std::int64_t>() < 0) {
    throw Invalid(join(path, key) + ": expected a non-negative integer");
  }
  return v.get<std::int64_t>();
}

std::string get_string(const Json& obj, const std::string& key, const std::string& path) {
  const Json& v = member(obj, key, path);
  if (!v.is_string()) throw Invalid(join(path, key) + ": expected a string");
  return v.get<std::string>();
}

bool get_bool(const Json& obj, const std::string& key, const std::string& path) {
  const Json& v = member(obj, key, path);
  if (!v.is_boolean()) throw Invalid(join(path, key) + ": expected true or false");
  return v.get<bool>();
}

Eigen::Vector3d as_vec3(const Json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 3) throw Invalid(path + ": expected an array of 3 numbers");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
      throw Invalid(path + ": expected an array of 3 finite numbers");
    }
    out[i] = v[i].get<double>();
  }
  return out;
}

Eigen::Vector3d get_vec3(const Json& obj, const std::string& key, const std::string& path) {
  return as_vec3(member(obj, key, path), join(path, key));
}

Eigen::Vector3d get_unit(const Json& obj, const std::string& key, const std::string& path) {
  const Eigen::Vector3d v = get_vec3(obj, key, path);
  if (std::abs(v.norm() - 1.0) > 1e-6) throw Invalid(join(path, key) + ": not a unit vector");
  return v;
}

const Json& get_array(const Json& obj, const std::string& key, const std::string& path) {
  const Json& v = member(obj, key, path);
  if (!v.is_array()) throw Invalid(join(path, key) + ": expected an array");
  return v;
}

PoseRecord get_pose(const Json& obj, const std::string& key, const std::string& path) {
  const std::string p = join(path, key);
  const Json& v = member(obj, key, path);
  PoseRecord pose;
  pose.position = get_vec3(v, "position", p);
  const Json& q = member(v, "quaternion_wxyz", p);
  if (!q.is_array() || q.size() != 4) throw Invalid(p + ".quaternion_wxyz: expected 4 numbers");
  double c[4];
  for (int i = 0; i < 4; ++i) {
    if (!q[i].is_number() || !std::isfinite(q[i].get<double>())) {
      throw Invalid(p + ".quaternion_wxyz: expected 4 finite numbers");
    }
    c[i] = q[i].get<double>();
  }
  pose.rotation = Eigen::Quaterniond(c[0], c[1], c[2], c[3]);
  if (std::abs(pose.rotation.norm() - 1.0) > 1e-6) throw Invalid(p + ".quaternion_wxyz: not a unit quaternion");
  return pose;
}

std::vector<Eigen::Vector3d> get_points(const Json& obj, const std::string& key, const std::string& path) {
  const Json& arr = get_array(obj, key, path);
  std::vector<Eigen::Vector3d> out;
  out.reserve(arr.size());
  for (std::size_t i = 0; i < arr.size(); ++i) {
    out.push_back(as_vec3(arr[i], join(path, key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

GraspRecord parse_grasp(const Json& g, const std::string& path) {
  GraspRecord r;
  r.id = get_count(g, "id", path);
  r.heuristic = get_string(g, "heuristic", path);
  r.approach = get_unit(g, "approach", path);
  r.target = get_vec3(g, "target", path);
  r.roll = get_number(g, "roll", path);
  r.preshape = get_string(g, "preshape", path);
  r.d_back = get_number(g, "d_back", path);
  if (r.d_back < 0.0) throw Invalid(path + ".d_back: negative");
  r.hand_pose = get_pose(g, "hand_pose", path);
  r.pregrasp_pose = get_pose(g, "pregrasp_pose", path);
  const Json& joints = member(g, "joints", path);
  if (!joints.is_object()) throw Invalid(path + ".joints: expected an object");
  for (auto it = joints.begin(); it != joints.end(); ++it) {
    r.joints[it.key()] = get_number(joints, it.key(), path + ".joints");
  }
  r.touches_support = get_bool(g, "touches_support", path);
  const Json& contacts = get_array(g, "contacts", path);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const std::string cp = path + ".contacts[" + std::to_string(i) + "]";
    ContactRecord c;
    c.position = get_vec3(contacts[i], "position", cp);
    c.normal = get_unit(contacts[i], "normal", cp);
    c.link = get_string(contacts[i], "link", cp);
    r.contacts.push_back(c);
  }
  r.force_closure = get_bool(g, "force_closure", path);
  r.epsilon = get_number(g, "epsilon", path);
  if (r.epsilon < 0.0) throw Invalid(path + ".epsilon: negative");
  if (r.force_closure && !(r.epsilon > 0.0)) {
    throw Invalid(path + ": force_closure with epsilon 0");
  }
  r.epsilon_linf = get_number(g, "epsilon_linf", path);
  r.volume = get_number(g, "volume", path);
  const Json& robust = member(g, "robust", path);
  if (!robust.is_null()) {
    RobustRecord rr;
    rr.fc_rate = get_number(robust, "fc_rate", path + ".robust");
    rr.epsilon_mean = get_number(robust, "epsilon_mean", path + ".robust");
    if (rr.fc_rate < 0.0 || rr.fc_rate > 1.0) throw Invalid(path + ".robust.fc_rate: outside [0, 1]");
    r.robust = rr;
  }
  r.time_ms = get_number(g, "time_ms", path);
  return r;
}

// The optional hand section: links with primitives, joints in tree order (each joint's parent link
// is the base link or the child of an earlier joint; every link but the base is a child once).
void parse_hand_geometry(const Json& hand, HandGeometryRecord* out) {
  const std::string p = "geometry.hand";
  const Json& links = get_array(hand, "links", p);
  if (links.empty()) throw Invalid(p + ".links: expected at least the base link");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const std::string lp = p + ".links[" + std::to_string(i) + "]";
    HandLinkRecord link;
    link.name = get_string(links[i], "name", lp);
    const Json& shapes = get_array(links[i], "shapes", lp);
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      const std::string sp = lp + ".shapes[" + std::to_string(k) + "]";
      HandShapeRecord shape;
      shape.kind = get_string(shapes[k], "kind", sp);
      if (shape.kind != "box" && shape.kind != "cylinder" && shape.kind != "sphere" && shape.kind != "mesh") {
        throw Invalid(sp + ".kind: unknown value '" + shape.kind + "' (box, cylinder, sphere, mesh)");
      }
      shape.size = get_vec3(shapes[k], "size", sp);
      if (shape.size.minCoeff() < 0.0) throw Invalid(sp + ".size: negative");
      shape.pose = get_pose(shapes[k], "pose", sp);
      link.shapes.push_back(shape);
    }
    out->links.push_back(std::move(link));
  }
  const Json& joints = get_array(hand, "joints", p);
  const auto n = static_cast<std::int64_t>(links.size());
  std::vector<bool> placed(links.size(), false);
  placed[0] = true;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const std::string jp = p + ".joints[" + std::to_string(i) + "]";
    HandJointRecord joint;
    joint.name = get_string(joints[i], "name", jp);
    joint.type = get_string(joints[i], "type", jp);
    if (joint.type != "revolute" && joint.type != "prismatic" && joint.type != "fixed") {
      throw Invalid(jp + ".type: unknown value '" + joint.type + "' (revolute, prismatic, fixed)");
    }
    const std::int64_t parent = get_count(joints[i], "parent", jp);
    const std::int64_t child = get_count(joints[i], "child", jp);
    if (parent >= n || child >= n) throw Invalid(jp + ": link index out of range");
    if (!placed[static_cast<std::size_t>(parent)]) throw Invalid(jp + ".parent: link not placed by an earlier joint");
    if (placed[static_cast<std::size_t>(child)]) throw Invalid(jp + ".child: link already has a parent");
    placed[static_cast<std::size_t>(child)] = true;
    joint.parent_link = static_cast<int>(parent);
    joint.child_link = static_cast<int>(child);
    joint.origin = get_pose(joints[i], "origin", jp);
    joint.axis = get_unit(joints[i], "axis", jp);
    out->joints.push_back(joint);
  }
  for (std::size_t i = 0; i < placed.size(); ++i) {
    if (!placed[i]) throw Invalid(p + ".links[" + std::to_string(i) + "]: no joint connects it to the base link");
  }
}

void parse_geometry(const Json& geo, GeometryRecord* out) {
  const std::string p = "geometry";
  const Json& mesh = member(geo, "mesh", p);
  out->vertices = get_points(mesh, "vertices", p + ".mesh");
  const Json& faces = get_array(mesh, "faces", p + ".mesh");
  const auto n = static_cast<std::int64_t>(out->vertices.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const Json& f = faces[i];
    std::array<int, 3> face{};
    if (!f.is_array() || f.size() != 3) throw Invalid(p + ".mesh.faces[" + std::to_string(i) + "]: expected 3 indices");
    for (int k = 0; k < 3; ++k) {
      if (!f[k].is_number_integer() || f[k].get<std::int64_t>() < 0 || f[k].get<std::int64_t>() >= n) {
        throw Invalid(p + ".mesh.faces[" + std::to_string(i) + "]: index out of range");
      }
      face[k] = static_cast<int>(f[k].get<std::int64_t>());
    }
    out->faces.push_back(face);
  }
  const Json& samples = member(geo, "samples", p);
  out->sample_points = get_points(samples, "points", p + ".samples");
  out->sample_normals = get_points(samples, "normals", p + ".samples");
  if (out->sample_normals.size() != out->sample_points.size()) {
    throw Invalid(p + ".samples: points and normals differ in length");
  }
  const Json& medial = member(geo, "medial", p);
  out->medial_centers = get_points(medial, "centers", p + ".medial");
  const Json& radii = get_array(medial, "radii", p + ".medial");
  if (radii.size() != out->medial_centers.size()) throw Invalid(p + ".medial: centers and radii differ in length");
  for (std::size_t i = 0; i < radii.size(); ++i) {
    if (!radii[i].is_number() || !std::isfinite(radii[i].get<double>()) || radii[i].get<double>() < 0.0) {
      throw Invalid(p + ".medial.radii[" + std::to_string(i) + "]: expected a finite non-negative number");
    }
    out->medial_radii.push_back(radii[i].get<double>());
  }
  const Json& slices = get_array(geo, "slices", p);
  for (std::size_t s = 0; s < slices.size(); ++s) {
    const std::string sp = p + ".slices[" + std::to_string(s) + "]";
    SliceRecord slice;
    slice.height = get_number(slices[s], "height", sp);
    const Json& clusters = get_array(slices[s], "clusters", sp);
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      const std::string cp = sp + ".clusters[" + std::to_string(c) + "]";
      SliceClusterRecord cluster;
      cluster.structure = get_string(clusters[c], "structure", cp);
      cluster.points = get_points(clusters[c], "points", cp);
      const Json& edges = get_array(clusters[c], "mst_edges", cp);
      const auto m = static_cast<std::int64_t>(cluster.points.size());
      for (const Json& e : edges) {
        if (!e.is_array() || e.size() != 2 || !e[0].is_number_integer() || !e[1].is_number_integer() ||
            e[0].get<std::int64_t>() < 0 || e[0].get<std::int64_t>() >= m || e[1].get<std::int64_t>() < 0 ||
            e[1].get<std::int64_t>() >= m) {
          throw Invalid(cp + ".mst_edges: expected index pairs into points");
        }
        cluster.mst_edges.push_back({static_cast<int>(e[0].get<std::int64_t>()), static_cast<int>(e[1].get<std::int64_t>())});
      }
      slice.clusters.push_back(std::move(cluster));
    }
    out->slices.push_back(std::move(slice));
  }
  if (geo.contains("hand")) parse_hand_geometry(geo["hand"], &out->hand);
}

void parse_result(const Json& doc, PlanResult* out) {
  if (!doc.is_object()) throw Invalid("document: expected a JSON object");
  out->schema = get_string(doc, "schema", "");
  if (out->schema != kResultSchema) {
    throw Invalid("schema: '" + out->schema + "' is not '" + kResultSchema + "'");
  }
  // Optional status block (absent means ok).
  out->status = StatusCode::kOk;
  if (doc.contains("status")) {
    const std::string code = get_string(doc["status"], "code", "status");
    bool known = false;
    for (StatusCode c : {StatusCode::kOk, StatusCode::kTimeout, StatusCode::kCancelled}) {
      if (code == status_code_name(c)) {
        out->status = c;
        known = true;
      }
    }
    if (!known) throw Invalid("status.code: unknown value '" + code + "'");
    out->status_message = get_string(doc["status"], "message", "status");
  }
  const Json& obj = member(doc, "object", "");
  ObjectInfo& o = out->object;
  o.name = get_string(obj, "name", "object");
  o.source = get_string(obj, "source", "object");
  o.bbox_min = get_vec3(obj, "bbox_min", "object");
  o.bbox_max = get_vec3(obj, "bbox_max", "object");
  if ((o.bbox_max - o.bbox_min).minCoeff() < 0.0) throw Invalid("object.bbox_max: below bbox_min");
  o.center_of_mass = get_vec3(obj, "center_of_mass", "object");
  o.center_of_mass_kind = get_string(obj, "center_of_mass_kind", "object");
  if (o.center_of_mass_kind != "solid" && o.center_of_mass_kind != "surface") {
    throw Invalid("object.center_of_mass_kind: expected 'solid' or 'surface'");
  }
  o.max_radius = get_number(obj, "max_radius", "object");
  if (!(o.max_radius > 0.0)) throw Invalid("object.max_radius: must be positive");
  o.triangles = get_count(obj, "triangles", "object");
  const Json& warnings = get_array(obj, "warnings", "object");
  o.warnings.clear();
  for (const Json& w : warnings) {
    if (!w.is_string()) throw Invalid("object.warnings: expected strings");
    o.warnings.push_back(w.get<std::string>());
  }
  out->planner = get_string(doc, "planner", "");
  if (out->planner != "medial" && out->planner != "grid" && out->planner != "surface-normal") {
    throw Invalid("planner: unknown value '" + out->planner + "'");
  }
  out->hand = get_string(doc, "hand", "");
  out->approach_axis = get_string(doc, "approach_axis", "palm_normal");
  ApproachConvention axis;
  if (!parse_approach_convention(out->approach_axis, &axis)) {
    throw Invalid("approach_axis: unknown value '" + out->approach_axis + "' (palm_normal, gcp)");
  }
  out->seed = 0;
  if (doc.contains("seed")) {
    if (!doc["seed"].is_number_unsigned() && !(doc["seed"].is_number_integer() && doc["seed"].get<std::int64_t>() >= 0)) {
      throw Invalid("seed: expected a non-negative integer");
    }
    out->seed = doc["seed"].get<std::uint64_t>();
  }
  const Json& params = member(doc, "params", "");
  if (!params.is_object()) throw Invalid("params: expected an object");
  out->params.clear();
  out->param_lists.clear();
  for (auto it = params.begin(); it != params.end(); ++it) {
    if (it->is_array()) {
      std::vector<double> values;
      for (const Json& v : *it) {
        if (!v.is_number() || !std::isfinite(v.get<double>())) throw Invalid("params." + it.key() + ": expected numbers");
        values.push_back(v.get<double>());
      }
      out->param_lists[it.key()] = values;
    } else {
      out->params[it.key()] = get_number(params, it.key(), "params");
    }
  }
  for (const char* required : {"resolution", "friction", "cone_edges", "k1", "k2", "k3", "d_thresh", "d_cut"}) {
    if (!out->params.count(required)) throw Invalid(std::string("params: missing key '") + required + "'");
  }
  const Json& t = member(doc, "timing_s", "");
  PlanTiming& tm = out->timing_s;
  tm.load = get_number(t, "load", "timing_s");
  tm.sampling = get_number(t, "sampling", "timing_s");
  tm.medial_axis = get_number(t, "medial_axis", "timing_s");
  tm.slices = get_number(t, "slices", "timing_s");
  tm.candidates = get_number(t, "candidates", "timing_s");
  tm.evaluation = get_number(t, "evaluation", "timing_s");
  tm.total = get_number(t, "total", "timing_s");
  const Json& c = member(doc, "counts", "");
  PlanCounts& n = out->counts;
  n.samples = get_count(c, "samples", "counts");
  n.medial_points = get_count(c, "medial_points", "counts");
  n.slices = get_count(c, "slices", "counts");
  const Json& clusters = member(c, "clusters", "counts");
  if (!clusters.is_object()) throw Invalid("counts.clusters: expected an object");
  n.clusters.clear();
  for (auto it = clusters.begin(); it != clusters.end(); ++it) {
    n.clusters[it.key()] = get_count(clusters, it.key(), "counts.clusters");
  }
  n.generated = get_count(c, "generated", "counts");
  n.filtered_by_size = get_count(c, "filtered_by_size", "counts");
  n.candidates = get_count(c, "candidates", "counts");
  n.evaluated = get_count(c, "evaluated", "counts");
  n.force_closure = get_count(c, "force_closure", "counts");

  const Json& grasps = get_array(doc, "grasps", "");
  out->grasps.clear();
  out->grasps.reserve(grasps.size());
  std::int64_t fc = 0;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const std::string gp = "grasps[" + std::to_string(i) + "]";
    out->grasps.push_back(parse_grasp(grasps[i], gp));
    if (out->grasps.back().id != static_cast<std::int64_t>(i)) throw Invalid(gp + ".id: expected " + std::to_string(i));
    fc += out->grasps.back().force_closure ? 1 : 0;
  }
  const auto count = static_cast<std::int64_t>(out->grasps.size());
  if (n.evaluated != count) throw Invalid("counts.evaluated: " + std::to_string(n.evaluated) + " but " + std::to_string(count) + " grasps");
  if (out->status == StatusCode::kOk && n.candidates != count) {
    throw Invalid("counts.candidates: " + std::to_string(n.candidates) + " but " + std::to_string(count) + " grasps");
  }
  if (n.candidates < count) throw Invalid("counts.candidates: fewer than the grasps");
  if (n.force_closure != fc) throw Invalid("counts.force_closure: " + std::to_string(n.force_closure) + " but " + std::to_string(fc) + " force-closure grasps");
  if (n.generated < n.filtered_by_size) throw Invalid("counts.filtered_by_size: exceeds generated");

  out->top.clear();
  if (doc.contains("top")) {
    const Json& top = get_array(doc, "top", "");
    for (const Json& v : top) {
      if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() >= count) {
        throw Invalid("top: expected indices into grasps");
      }
      out->top.push_back(v.get<std::int64_t>());
    }
  }
  out->geometry = GeometryRecord();
  if (doc.contains("geometry")) parse_geometry(doc["geometry"], &out->geometry);
}

}  // namespace

std::string result_to_json(const PlanResult& r, bool with_geometry, int indent) {
  Json doc;
  doc["schema"] = r.schema;
  doc["status"] = Json{{"code", status_code_name(r.status)}, {"message", r.status_message}};
  const ObjectInfo& o = r.object;
  doc["object"] = Json{{"name", o.name},
                       {"source", o.source},
                       {"bbox_min", vec3(o.bbox_min, "bbox_min")},
                       {"bbox_max", vec3(o.bbox_max, "bbox_max")},
                       {"center_of_mass", vec3(o.center_of_mass, "center_of_mass")},
                       {"center_of_mass_kind", o.center_of_mass_kind},
                       {"max_radius", finite(o.max_radius, "max_radius")},
                       {"triangles", o.triangles},
                       {"warnings", o.warnings}};
  doc["planner"] = r.planner;
  doc["hand"] = r.hand;
  doc["approach_axis"] = r.approach_axis;
  doc["seed"] = r.seed;
  Json params = Json::object();
  for (const auto& [key, value] : r.params) params[key] = finite(value, key.c_str());
  for (const auto& [key, values] : r.param_lists) {
    Json arr = Json::array();
    for (double v : values) arr.push_back(finite(v, key.c_str()));
    params[key] = arr;
  }
  doc["params"] = params;
  const PlanTiming& t = r.timing_s;
  doc["timing_s"] = Json{{"load", t.load},         {"sampling", t.sampling},
                         {"medial_axis", t.medial_axis}, {"slices", t.slices},
                         {"candidates", t.candidates}, {"evaluation", t.evaluation},
                         {"total", t.total}};
  const PlanCounts& n = r.counts;
  Json clusters = Json::object();
  for (const auto& [name, count] : n.clusters) clusters[name] = count;
  doc["counts"] = Json{{"samples", n.samples},
                       {"medial_points", n.medial_points},
                       {"slices", n.slices},
                       {"clusters", clusters},
                       {"generated", n.generated},
                       {"filtered_by_size", n.filtered_by_size},
                       {"candidates", n.candidates},
                       {"evaluated", n.evaluated},
                       {"force_closure", n.force_closure}};
  Json grasps = Json::array();
  for (const GraspRecord& g : r.grasps) grasps.push_back(grasp_json(g));
  doc["grasps"] = std::move(grasps);
  doc["top"] = r.top;
  if (with_geometry && !r.geometry.empty()) doc["geometry"] = geometry_json(r.geometry);
  return doc.dump(indent) + "\n";
}

Status result_from_json(const std::string& text, const std::string& source, PlanResult* out) {
  Json doc = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) {
    // Re-parse with exceptions only to obtain the reason: a syntax error with its byte position,
    // or a number out of range (out_of_range 406, e.g. 1E77546).
    try {
      const Json reparsed = Json::parse(text);
      (void)reparsed;
    } catch (const Json::exception& e) {
      return Status(StatusCode::kInvalidInput, "'" + source + "' is not valid JSON: " + e.what());
    }
    return Status(StatusCode::kInvalidInput, "'" + source + "' is not valid JSON");
  }
  try {
    parse_result(doc, out);
  } catch (const Invalid& e) {
    return Status(StatusCode::kInvalidInput, "'" + source + "' is not a valid result: " + e.what());
  } catch (const Json::exception& e) {
    return Status(StatusCode::kInvalidInput, "'" + source + "' is not a valid result: " + e.what());
  }
  return Status();
}

Status write_result_file(const std::string& path, const PlanResult& result, bool with_geometry) {
  std::string text;
  try {
    text = result_to_json(result, with_geometry);
  } catch (const std::invalid_argument& e) {
    return Status(StatusCode::kInternal, "cannot write '" + path + "': " + e.what());
  }
  return write_file_atomically(path, text);
}

Status read_result_file(const std::string& path, PlanResult* out) {
  constexpr std::int64_t kMaxBytes = std::int64_t{2} << 30;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return Status(StatusCode::kIoError, "cannot read '" + path + "': no such file");
  if (!S_ISREG(st.st_mode)) return Status(StatusCode::kIoError, "cannot read '" + path + "': not a regular file");
  if (st.st_size > kMaxBytes) return Status(StatusCode::kInvalidInput, "'" + path + "' is larger than 2 GiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(StatusCode::kIoError, "cannot read '" + path + "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Status(StatusCode::kIoError, "cannot read '" + path + "'");
  return result_from_json(buffer.str(), path, out);
}

}  // namespace medial_grasp
