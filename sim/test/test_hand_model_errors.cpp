// Bad URDFs and companion files give a Status naming the file and the problem (issue 6).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

#include "medial_grasp/sim/hand_model.hpp"

namespace medial_grasp {
namespace {

namespace fs = std::filesystem;

class HandModelErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("medial_grasp_hand_errors_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Writes a URDF body and a minimal companion naming it; returns the status of loading.
  Status load(const std::string& robot_body, const std::string& companion_extra = "") {
    std::ofstream(dir_ / "hand.urdf") << "<?xml version=\"1.0\"?>\n<robot name=\"h\">\n" << robot_body << "</robot>\n";
    std::ofstream(dir_ / "hand.hand.json")
        << R"({"schema": "medial_grasp/hand/1", "name": "h", "urdf": "hand.urdf", "palm_links": ["palm"],
              "palm_normal": [-1, 0, 0], "palm_center": [0, 0, 0], "finger_direction": [0, 0, 1],
              "largest_ball_diameter": 0.05, "aperture": 0.05, "default_preshape": "open",
              "preshapes": {"open": {"tool_frame": "palm", "joints": {}}},
              "fingers": [{"name": "f", "joints": ["j"], "closing_direction": [1]}])"
        << companion_extra << "}\n";
    HandModel model;
    return HandModel::load((dir_ / "hand.hand.json").string(), &model);
  }

  static std::string link(const std::string& name, const std::string& geometry = "") {
    return "<link name=\"" + name + "\">" +
           (geometry.empty() ? std::string() : "<collision><geometry>" + geometry + "</geometry></collision>") +
           "</link>\n";
  }
  static std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                           const std::string& child, bool limit = true) {
    return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" +
           child + "\"/><axis xyz=\"0 1 0\"/>" +
           (limit ? "<limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>" : "") + "</joint>\n";
  }
  std::string base() const {
    return link("hand_base") + link("palm", "<box size=\"0.01 0.01 0.01\"/>") + link("finger", "<box size=\"0.01 0.01 0.04\"/>") +
           joint("p", "fixed", "hand_base", "palm", false);
  }

  /// Loads the minimal valid hand with `companion_extra` added to its companion file and expects
  /// kInvalidInput with a message containing every one of `parts`.
  void expect_rejected(const std::string& companion_extra, std::initializer_list<const char*> parts) {
    const Status s = load(base() + joint("j", "revolute", "palm", "finger"), companion_extra);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << s.to_string();
    for (const char* part : parts) EXPECT_NE(s.message().find(part), std::string::npos) << s.message();
  }

  fs::path dir_;
};

TEST_F(HandModelErrors, ValidMinimalHandLoads) {
  const Status s = load(base() + joint("j", "revolute", "palm", "finger"));
  EXPECT_TRUE(s.ok()) << s.to_string();
}

TEST_F(HandModelErrors, MissingLimits) {
  const Status s = load(base() + joint("j", "revolute", "palm", "finger", false));
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("hand.urdf"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("limit"), std::string::npos) << s.message();
}

TEST_F(HandModelErrors, UnknownJointType) {
  const Status s = load(base() + joint("j", "telescopic", "palm", "finger"));
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("hand.urdf"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("telescopic"), std::string::npos) << s.message();
}

TEST_F(HandModelErrors, FloatingJointIsUnsupported) {
  const Status s = load(base() + joint("j", "floating", "palm", "finger", false));
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("'j'"), std::string::npos) << s.message();
}

TEST_F(HandModelErrors, KinematicLoop) {
  const Status s = load(base() + joint("j", "revolute", "palm", "finger") + joint("k", "revolute", "finger", "palm"));
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("hand.urdf"), std::string::npos) << s.message();
}

TEST_F(HandModelErrors, LinkWithTwoParents) {
  const Status s = load(base() + link("extra") + joint("j", "revolute", "palm", "finger") +
                        joint("k", "revolute", "extra", "finger") + joint("e", "fixed", "hand_base", "extra", false));
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
}

TEST_F(HandModelErrors, MalformedXml) {
  const Status s = load("<link name=\"hand_base\">");
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("hand.urdf"), std::string::npos);
}

TEST_F(HandModelErrors, MissingFiles) {
  HandModel model;
  Status s = HandModel::load((dir_ / "nothing.hand.json").string(), &model);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(s.message().find("nothing.hand.json"), std::string::npos);
  s = HandModel::load_urdf((dir_ / "nothing.urdf").string(), &model);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  // Companion present, URDF missing.
  load(base() + joint("j", "revolute", "palm", "finger"));
  fs::remove(dir_ / "hand.urdf");
  s = HandModel::load((dir_ / "hand.hand.json").string(), &model);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(s.message().find("hand.urdf"), std::string::npos);
  EXPECT_FALSE(model.loaded());
}

TEST_F(HandModelErrors, MissingMeshFile) {
  const Status s = load(link("hand_base") + link("palm", "<mesh filename=\"package://no_pkg/meshes/palm.stl\"/>") +
                        link("finger") + joint("p", "fixed", "hand_base", "palm", false) +
                        joint("j", "revolute", "palm", "finger"));
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(s.message().find("palm.stl"), std::string::npos) << s.message();
}

TEST_F(HandModelErrors, RelativeAndPackageMeshPathsResolve) {
  fs::create_directories(dir_ / "meshes");
  std::ofstream(dir_ / "meshes" / "palm.stl") << "solid x\nendsolid x\n";
  const std::string pkg = dir_.filename().string();
  Status s = load(link("hand_base") + link("palm", "<mesh filename=\"meshes/palm.stl\"/>") +
                  link("finger", "<mesh filename=\"package://" + pkg + "/meshes/palm.stl\"/>") +
                  joint("p", "fixed", "hand_base", "palm", false) + joint("j", "revolute", "palm", "finger"));
  ASSERT_TRUE(s.ok()) << s.to_string();
  HandModel model;
  ASSERT_TRUE(HandModel::load((dir_ / "hand.hand.json").string(), &model).ok());
  const auto& palm = model.links()[static_cast<std::size_t>(model.link_index("palm"))];
  const auto& finger = model.links()[static_cast<std::size_t>(model.link_index("finger"))];
  EXPECT_EQ(fs::path(palm.shapes.at(0).mesh_path), fs::absolute(dir_ / "meshes" / "palm.stl").lexically_normal());
  EXPECT_EQ(finger.shapes.at(0).mesh_path, palm.shapes.at(0).mesh_path);
}

TEST_F(HandModelErrors, CompanionErrorsNameTheField) {
  Status s = load(base() + joint("j", "revolute", "palm", "finger"), R"(, "fingers": [{"name": "f", "joints": ["nope"], "closing_direction": [1]}])");
  // Duplicate key: nlohmann keeps the last one, which names an unknown joint.
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("nope"), std::string::npos) << s.message();
  std::ofstream(dir_ / "bad.hand.json") << R"({"schema": "medial_grasp/hand/9"})";
  HandModel model;
  s = HandModel::load((dir_ / "bad.hand.json").string(), &model);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("schema"), std::string::npos);
  std::ofstream(dir_ / "broken.hand.json") << "{ not json";
  s = HandModel::load((dir_ / "broken.hand.json").string(), &model);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("broken.hand.json"), std::string::npos);
}

TEST_F(HandModelErrors, GcpBallDiameterMustBePositive) {
  const Status s = load(base() + joint("j", "revolute", "palm", "finger"), R"(, "gcp_largest_ball_diameter": -0.1)");
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("gcp_largest_ball_diameter"), std::string::npos) << s.message();
}

TEST_F(HandModelErrors, EndFaceDiameterMustNameAPreshape) {
  expect_rejected(R"(, "largest_end_face_diameter": {"closed": 0.05})",
                  {"largest_end_face_diameter", "'closed' is not among the preshapes"});
}

TEST_F(HandModelErrors, EndFaceDiameterMustBeFiniteAndNotNegative) {
  expect_rejected(R"(, "gcp_largest_end_face_diameter": {"open": -0.01})", {"gcp_largest_end_face_diameter", ">= 0"});
}

TEST_F(HandModelErrors, EndFaceDiameterMustBeAnObject) {
  expect_rejected(R"(, "largest_end_face_diameter": 0.05)", {"largest_end_face_diameter", "must be an object"});
}

TEST_F(HandModelErrors, ThumbReachMustBePositive) {
  const Status s = load(base() + joint("j", "revolute", "palm", "finger"), R"(, "thumb_reach": 0)");
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("thumb_reach"), std::string::npos) << s.message();
}

TEST_F(HandModelErrors, ThumbSideRoomMustBePositive) {
  const Status s = load(base() + joint("j", "revolute", "palm", "finger"), R"(, "thumb_side_room": -0.05)");
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("thumb_side_room"), std::string::npos) << s.message();
}

TEST_F(HandModelErrors, PinchWidthMustBePositive) {
  expect_rejected(R"(, "pinch_width": 0, "pinch_shift": 0.03)", {"pinch_width", "positive finite"});
}

TEST_F(HandModelErrors, PinchFiguresComeTogether) {
  expect_rejected(R"(, "pinch_width": 0.05)", {"pinch_width", "pinch_shift", "together"});
}

TEST_F(HandModelErrors, GcpPinchFiguresComeTogether) {
  expect_rejected(R"(, "gcp_pinch_shift": 0.05)", {"gcp_pinch_width", "gcp_pinch_shift", "together"});
}

TEST_F(HandModelErrors, FlatPinchWidthNeedsItsShift) {
  expect_rejected(R"(, "flat_pinch_width": 0.06)", {"flat_pinch_width", "pinch_shift"});
  expect_rejected(R"(, "pinch_width": 0.05, "pinch_shift": 0.03, "gcp_flat_pinch_width": 0.06)",
                  {"gcp_flat_pinch_width", "gcp_pinch_shift"});
  expect_rejected(R"(, "pinch_width": 0.05, "pinch_shift": 0.03, "flat_pinch_width": -1)",
                  {"flat_pinch_width", "positive finite"});
}

TEST_F(HandModelErrors, PreshapeOutsideLimits) {
  const Status s = load(base() + joint("j", "revolute", "palm", "finger"),
                        R"(, "preshapes": {"open": {"tool_frame": "palm", "joints": {"j": 2.0}}})");
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("outside"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace medial_grasp
