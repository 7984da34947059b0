#include "medial_grasp/sim/approach_convention.hpp"

namespace medial_grasp {

const char* approach_convention_name(ApproachConvention convention) {
  return convention == ApproachConvention::kGraspCenterPoint ? "gcp" : "palm_normal";
}

bool parse_approach_convention(const std::string& name, ApproachConvention* convention) {
  if (name == "palm_normal" || name == "palm") {
    *convention = ApproachConvention::kPalmNormal;
    return true;
  }
  if (name == "gcp") {
    *convention = ApproachConvention::kGraspCenterPoint;
    return true;
  }
  return false;
}

}  // namespace medial_grasp
