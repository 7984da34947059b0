#include "medial_grasp/sim/hand_description.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

namespace medial_grasp {
namespace {

using nlohmann::json;

Status invalid(const std::string& path, const std::string& what) {
  return Status(StatusCode::kInvalidInput, path + ": " + what);
}

bool read_vector(const json& j, const char* key, Eigen::Vector3d* out, std::string* error) {
  if (!j.contains(key)) {
    *error = std::string("missing field '") + key + "'";
    return false;
  }
  const json& v = j.at(key);
  if (!v.is_array() || v.size() != 3) {
    *error = std::string("field '") + key + "' must be an array of 3 numbers";
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
      *error = std::string("field '") + key + "' has a non-finite or non-numeric entry";
      return false;
    }
    (*out)[i] = v[i].get<double>();
  }
  return true;
}

bool read_unit(const json& j, const char* key, Eigen::Vector3d* out, std::string* error) {
  if (!read_vector(j, key, out, error)) return false;
  const double n = out->norm();
  if (std::abs(n - 1.0) > 1e-3) {
    std::ostringstream s;
    s << "field '" << key << "' must be a unit vector (norm " << n << ")";
    *error = s.str();
    return false;
  }
  out->normalize();
  return true;
}

bool read_string_list(const json& j, const char* key, std::vector<std::string>* out,
                      std::string* error) {
  if (!j.contains(key) || !j.at(key).is_array()) {
    *error = std::string("field '") + key + "' must be an array of strings";
    return false;
  }
  out->clear();
  for (const auto& e : j.at(key)) {
    if (!e.is_string()) {
      *error = std::string("field '") + key + "' must contain strings only";
      return false;
    }
    out->push_back(e.get<std::string>());
  }
  return true;
}

bool read_number_list(const json& j, const char* key, std::vector<double>* out, std::string* error) {
  if (!j.contains(key) || !j.at(key).is_array()) {
    *error = std::string("field '") + key + "' must be an array of numbers";
    return false;
  }
  out->clear();
  for (const auto& e : j.at(key)) {
    if (!e.is_number() || !std::isfinite(e.get<double>())) {
      *error = std::string("field '") + key + "' must contain finite numbers only";
      return false;
    }
    out->push_back(e.get<double>());
  }
  return true;
}

bool read_positive(const json& j, const char* key, double* out, std::string* error) {
  if (!j.contains(key) || !j.at(key).is_number()) {
    *error = std::string("missing numeric field '") + key + "'";
    return false;
  }
  *out = j.at(key).get<double>();
  if (!std::isfinite(*out) || *out <= 0.0) {
    *error = std::string("field '") + key + "' must be a positive finite number";
    return false;
  }
  return true;
}

/// Reads the optional object `key` of preshape name to a finite length >= 0 [m]; every name must be
/// one of d's preshapes (parsed before). Leaves `out` untouched when the field is absent.
bool read_preshape_lengths(const json& j, const char* key, const HandDescription& d,
                           std::map<std::string, double>* out, std::string* error) {
  if (!j.contains(key)) return true;
  if (!j.at(key).is_object()) {
    *error = std::string("field '") + key + "' must be an object of preshape names to lengths";
    return false;
  }
  out->clear();
  for (const auto& [name, value] : j.at(key).items()) {
    if (d.find_preshape(name) == nullptr) {
      *error = std::string("field '") + key + "': '" + name + "' is not among the preshapes";
      return false;
    }
    if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0.0) {
      *error = std::string("field '") + key + "': '" + name + "' must be a finite number >= 0";
      return false;
    }
    (*out)[name] = value.get<double>();
  }
  return true;
}

bool read_string(const json& j, const char* key, std::string* out, std::string* error) {
  if (!j.contains(key) || !j.at(key).is_string()) {
    *error = std::string("missing string field '") + key + "'";
    return false;
  }
  *out = j.at(key).get<std::string>();
  return true;
}

bool parse(const json& j, const std::string& folder, HandDescription* d, std::string* error) {
  if (!j.is_object()) {
    *error = "top level must be a JSON object";
    return false;
  }
  if (!read_string(j, "schema", &d->schema, error)) return false;
  if (d->schema != kHandDescriptionSchema) {
    *error = "unsupported schema '" + d->schema + "' (expected '" + kHandDescriptionSchema + "')";
    return false;
  }
  std::string urdf;
  if (!read_string(j, "name", &d->name, error) || !read_string(j, "urdf", &urdf, error)) return false;
  const std::filesystem::path urdf_path(urdf);
  d->urdf_path = (urdf_path.is_absolute() ? urdf_path : std::filesystem::path(folder) / urdf_path)
                     .lexically_normal()
                     .string();
  if (j.contains("base_link") && !read_string(j, "base_link", &d->base_link, error)) return false;
  if (!read_string_list(j, "palm_links", &d->palm_links, error)) return false;
  if (!read_unit(j, "palm_normal", &d->palm_normal_H, error) ||
      !read_vector(j, "palm_center", &d->palm_center_H, error) ||
      !read_unit(j, "finger_direction", &d->finger_direction_H, error)) {
    return false;
  }
  if (std::abs(d->palm_normal_H.dot(d->finger_direction_H)) > 1e-3) {
    *error = "palm_normal and finger_direction must be perpendicular";
    return false;
  }
  d->gcp_approach_axis_H = d->palm_normal_H;
  if (j.contains("gcp_approach_axis") &&
      !read_unit(j, "gcp_approach_axis", &d->gcp_approach_axis_H, error)) {
    return false;
  }
  if (!read_positive(j, "largest_ball_diameter", &d->largest_ball_diameter, error)) return false;
  d->gcp_largest_ball_diameter = d->largest_ball_diameter;
  if (j.contains("gcp_largest_ball_diameter") &&
      !read_positive(j, "gcp_largest_ball_diameter", &d->gcp_largest_ball_diameter, error)) {
    return false;
  }
  if (j.contains("thumb_side_room") && !read_positive(j, "thumb_side_room", &d->thumb_side_room, error)) {
    return false;
  }
  if (j.contains("thumb_reach") && !read_positive(j, "thumb_reach", &d->thumb_reach, error)) {
    return false;
  }
  if (j.contains("pinch_width") && !read_positive(j, "pinch_width", &d->pinch_width, error)) return false;
  if (j.contains("pinch_shift") && !read_positive(j, "pinch_shift", &d->pinch_shift, error)) return false;
  if (j.contains("pinch_width") != j.contains("pinch_shift")) {
    *error = "fields 'pinch_width' and 'pinch_shift' must be given together";
    return false;
  }
  if (j.contains("gcp_pinch_width") && !read_positive(j, "gcp_pinch_width", &d->gcp_pinch_width, error)) {
    return false;
  }
  if (j.contains("gcp_pinch_shift") && !read_positive(j, "gcp_pinch_shift", &d->gcp_pinch_shift, error)) {
    return false;
  }
  if (j.contains("gcp_pinch_width") != j.contains("gcp_pinch_shift")) {
    *error = "fields 'gcp_pinch_width' and 'gcp_pinch_shift' must be given together";
    return false;
  }
  for (const auto& [field, value, shift] :
       {std::tuple<const char*, double*, const char*>{"flat_pinch_width", &d->flat_pinch_width, "pinch_shift"},
        {"gcp_flat_pinch_width", &d->gcp_flat_pinch_width, "gcp_pinch_shift"}}) {
    if (!j.contains(field)) continue;
    if (!read_positive(j, field, value, error)) return false;
    if (!j.contains(shift)) {
      *error = std::string("field '") + field + "' needs '" + shift + "' (the shift it places objects by)";
      return false;
    }
  }
  if (!read_positive(j, "aperture", &d->aperture, error) ||
      !read_string(j, "default_preshape", &d->default_preshape, error)) {
    return false;
  }
  if (!j.contains("preshapes") || !j.at("preshapes").is_object() || j.at("preshapes").empty()) {
    *error = "field 'preshapes' must be a non-empty object";
    return false;
  }
  d->preshapes.clear();
  for (const auto& [name, p] : j.at("preshapes").items()) {
    HandPreshape preshape;
    preshape.name = name;
    if (!p.is_object() || !read_string(p, "tool_frame", &preshape.tool_frame, error)) {
      *error = "preshape '" + name + "': " + (error->empty() ? "must be an object" : *error);
      return false;
    }
    if (p.contains("description") && p.at("description").is_string()) {
      preshape.description = p.at("description").get<std::string>();
    }
    if (!p.contains("joints") || !p.at("joints").is_object()) {
      *error = "preshape '" + name + "': field 'joints' must be an object";
      return false;
    }
    for (const auto& [joint, value] : p.at("joints").items()) {
      if (!value.is_number() || !std::isfinite(value.get<double>())) {
        *error = "preshape '" + name + "': joint '" + joint + "' must be a finite number";
        return false;
      }
      preshape.joints.emplace_back(joint, value.get<double>());
    }
    d->preshapes.push_back(std::move(preshape));
  }
  if (d->find_preshape(d->default_preshape) == nullptr) {
    *error = "default_preshape '" + d->default_preshape + "' is not among the preshapes";
    return false;
  }
  if (!read_preshape_lengths(j, "largest_end_face_diameter", *d, &d->largest_end_face_diameter, error)) {
    return false;
  }
  d->gcp_largest_end_face_diameter = d->largest_end_face_diameter;
  if (!read_preshape_lengths(j, "gcp_largest_end_face_diameter", *d, &d->gcp_largest_end_face_diameter,
                             error)) {
    return false;
  }
  if (!j.contains("fingers") || !j.at("fingers").is_array() || j.at("fingers").empty()) {
    *error = "field 'fingers' must be a non-empty array";
    return false;
  }
  d->fingers.clear();
  for (const auto& f : j.at("fingers")) {
    HandFinger finger;
    if (!f.is_object() || !read_string(f, "name", &finger.name, error) ||
        !read_string_list(f, "joints", &finger.joints, error) ||
        !read_number_list(f, "closing_direction", &finger.closing_direction, error)) {
      *error = "finger: " + (error->empty() ? std::string("must be an object") : *error);
      return false;
    }
    if (finger.joints.empty() || finger.joints.size() != finger.closing_direction.size()) {
      *error = "finger '" + finger.name + "': joints and closing_direction must be non-empty and "
               "of equal length";
      return false;
    }
    for (double s : finger.closing_direction) {
      if (s != 1.0 && s != -1.0) {
        *error = "finger '" + finger.name + "': closing_direction entries must be +1 or -1";
        return false;
      }
    }
    d->fingers.push_back(std::move(finger));
  }
  d->actuators.clear();
  if (j.contains("actuators")) {
    if (!j.at("actuators").is_array()) {
      *error = "field 'actuators' must be an array";
      return false;
    }
    for (const auto& a : j.at("actuators")) {
      HandActuator actuator;
      if (!a.is_object() || !read_string(a, "name", &actuator.name, error) ||
          !read_string_list(a, "joints", &actuator.joints, error) ||
          !read_number_list(a, "ratios", &actuator.ratios, error) ||
          !read_positive(a, "max_torque", &actuator.max_torque, error)) {
        *error = "actuator: " + (error->empty() ? std::string("must be an object") : *error);
        return false;
      }
      if (actuator.joints.empty() || actuator.joints.size() != actuator.ratios.size()) {
        *error = "actuator '" + actuator.name + "': joints and ratios must be non-empty and of "
                 "equal length";
        return false;
      }
      d->actuators.push_back(std::move(actuator));
    }
  }
  return true;
}

}  // namespace

double HandDescription::largest_ball_diameter_for(ApproachConvention convention) const {
  return convention == ApproachConvention::kGraspCenterPoint ? gcp_largest_ball_diameter
                                                              : largest_ball_diameter;
}

const std::map<std::string, double>& HandDescription::largest_end_face_diameter_for(
    ApproachConvention convention) const {
  return convention == ApproachConvention::kGraspCenterPoint ? gcp_largest_end_face_diameter
                                                              : largest_end_face_diameter;
}

HandSpec HandDescription::to_hand_spec(ApproachConvention convention) const {
  HandSpec spec;
  spec.name = name;
  for (const auto& p : preshapes) spec.preshapes.push_back(p.name);
  spec.default_preshape = default_preshape;
  spec.palm_normal_H = palm_normal_H;
  spec.palm_center_H = palm_center_H;
  spec.finger_direction_H = finger_direction_H;
  spec.largest_ball_diameter = largest_ball_diameter_for(convention);
  spec.largest_end_face_diameter = largest_end_face_diameter_for(convention);
  spec.aperture = aperture;
  // With the grasp centre point frame the thumb opens in a V towards the object, not along the
  // approach: no room to rest objects against.
  spec.thumb_side_room = convention == ApproachConvention::kPalmNormal ? thumb_side_room : 0.0;
  spec.thumb_reach = convention == ApproachConvention::kPalmNormal ? thumb_reach : 0.0;
  const bool gcp = convention == ApproachConvention::kGraspCenterPoint;
  spec.pinch_width = gcp ? gcp_pinch_width : pinch_width;
  spec.pinch_shift = gcp ? gcp_pinch_shift : pinch_shift;
  spec.flat_pinch_width = gcp ? gcp_flat_pinch_width : flat_pinch_width;
  return spec;
}

const HandPreshape* HandDescription::find_preshape(const std::string& preshape) const {
  for (const auto& p : preshapes) {
    if (p.name == preshape) return &p;
  }
  return nullptr;
}

Status load_hand_description(const std::string& path, HandDescription* out) {
  if (out == nullptr) throw std::invalid_argument("load_hand_description: out is null");
  // Companion files are a few KiB: refuse devices, directories and anything huge before reading.
  constexpr std::uintmax_t kMaxCompanionBytes = std::uintmax_t{4} << 20;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status(StatusCode::kIoError, path + ": cannot open the hand companion file (missing or not a regular file)");
  }
  if (std::filesystem::file_size(path, ec) > kMaxCompanionBytes || ec) {
    return invalid(path, "hand companion file larger than the limit of 4 MiB");
  }
  std::ifstream in(path);
  if (!in) return Status(StatusCode::kIoError, path + ": cannot open the hand companion file");
  // Companion files nest three levels; a deeply nested hostile file would make the parser build a
  // huge tree before any check, so it stops at kMaxJsonDepth.
  constexpr int kMaxJsonDepth = 32;
  struct TooDeep {};
  json j;
  try {
    j = json::parse(in, [](int depth, json::parse_event_t, json&) {
      if (depth > kMaxJsonDepth) throw TooDeep{};
      return true;
    });
  } catch (const TooDeep&) {
    return invalid(path, "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  } catch (const json::exception& e) {
    return invalid(path, std::string("malformed JSON: ") + e.what());
  }
  HandDescription d;
  std::string error;
  const std::string folder = std::filesystem::absolute(path).parent_path().string();
  try {
    if (!parse(j, folder, &d, &error)) return invalid(path, error);
  } catch (const json::exception& e) {
    return invalid(path, std::string("unexpected JSON content: ") + e.what());
  }
  *out = std::move(d);
  return Status::ok_status();
}

}  // namespace medial_grasp
