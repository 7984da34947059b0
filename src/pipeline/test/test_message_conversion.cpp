// Conversions between the project's types and the DDS messages (issue 8): exact round trips and
// rejection of hostile samples.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <medial_grasp_interfaces/msg/GraspCandidates.h>
#include <medial_grasp_interfaces/msg/GraspResult.h>
#include <medial_grasp_interfaces/msg/Header.h>
#include <medial_grasp_interfaces/msg/MedialAxis.h>
#include <medial_grasp_interfaces/msg/ObjectRequest.h>
#include <medial_grasp_interfaces/msg/PlannerStatus.h>
#include <medial_grasp_interfaces/msg/SliceStructures.h>
#include <medial_grasp_interfaces/msg/SurfaceSamples.h>

#include "medial_grasp/pipeline/message_conversion.hpp"

namespace mg = medial_grasp;
namespace msg = medial_grasp_interfaces::msg;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

mg::MessageHeader header() {
  mg::MessageHeader h;
  h.request_id = "req-1";
  h.object_id = "salt_can";
  h.seq = 7;
  return h;
}

mg::SurfaceSamples samples() {
  mg::SurfaceSamples s;
  s.points = {{0.1, 0.2, 1.0 / 3.0}, {-0.05, 0.0, 0.123456789012345678}};
  s.normals = {{0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}};
  s.resolution = 0.01;
  s.bbox_min = {-0.1, -0.1, 0.0};
  s.bbox_max = {0.1, 0.1, 0.2};
  s.center_of_mass = {0.0, 0.0, 0.1};
  s.center_of_mass_kind = mg::CenterOfMassKind::kSolid;
  s.max_radius = 0.17;
  return s;
}

mg::CandidateList candidates() {
  mg::CandidateList list;
  for (std::uint32_t i = 0; i < 3; ++i) {
    mg::GraspCandidate c;
    c.id = i;
    c.approach_O = Eigen::Vector3d(0.0, 1.0, -1.0 - i);
    c.target_O = Eigen::Vector3d(0.01 * i, 0.0, 0.05);
    c.roll = 0.25 * M_PI * i;
    c.preshape = i == 1 ? "power" : "parallel";
    c.d_back = 0.025 * i;
    c.heuristic = i == 2 ? mg::Heuristic::kTopBottom : mg::Heuristic::kCircle;
    c.slice = static_cast<int>(i);
    c.clusters = {1, 2};
    list.candidates.push_back(c);
  }
  list.generated = 5;
  list.filtered_by_size = 2;
  return list;
}

mg::GraspRecord outcome() {
  mg::GraspRecord g;
  g.hand_pose.position = {0.1, 0.2, 0.3};
  g.hand_pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  g.pregrasp_pose.position = {0.1, 0.2, 0.4};
  g.joints = {{"thumb", 0.5}, {"index", 1.0 / 7.0}};
  g.touches_support = true;
  g.contacts.push_back({{0.01, 0.02, 0.03}, Eigen::Vector3d(1, 1, 0).normalized(), "index_distal"});
  g.force_closure = true;
  g.epsilon = 0.0123;
  g.epsilon_linf = 0.0456;
  g.volume = 1e-9;
  return g;
}

}  // namespace

TEST(MessageConversion, SurfaceSamplesRoundTripBitExact) {
  msg::SurfaceSamples m;
  ASSERT_TRUE(mg::samples_to_message(samples(), header(), &m).ok());
  mg::MessageHeader h;
  mg::SurfaceSamples back;
  const mg::Status s = mg::samples_from_message(m, &h, &back);
  ASSERT_TRUE(s.ok()) << s.to_string();
  EXPECT_EQ(h.request_id, "req-1");
  EXPECT_EQ(h.seq, 7u);
  ASSERT_EQ(back.points.size(), 2u);
  EXPECT_EQ(back.points[0].z(), 1.0 / 3.0);
  EXPECT_EQ(back.points[1].z(), 0.123456789012345678);
  EXPECT_EQ(back.normals[1], Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(back.center_of_mass_kind, mg::CenterOfMassKind::kSolid);
  EXPECT_EQ(back.max_radius, 0.17);
}

TEST(MessageConversion, SurfaceSamplesWithMismatchedNormalsAreRejected) {
  msg::SurfaceSamples m;
  ASSERT_TRUE(mg::samples_to_message(samples(), header(), &m).ok());
  m.normals().pop_back();
  mg::MessageHeader h;
  mg::SurfaceSamples back;
  EXPECT_EQ(mg::samples_from_message(m, &h, &back).code(), mg::StatusCode::kInvalidInput);
}

TEST(MessageConversion, SurfaceSamplesWithNaNAreRejected) {
  msg::SurfaceSamples m;
  ASSERT_TRUE(mg::samples_to_message(samples(), header(), &m).ok());
  m.points()[4] = kNaN;
  mg::MessageHeader h;
  mg::SurfaceSamples back;
  const mg::Status s = mg::samples_from_message(m, &h, &back);
  EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("req-1"), std::string::npos) << s.message();
}

TEST(MessageConversion, SampleWithoutRequestIdIsRejected) {
  mg::MessageHeader h = header();
  msg::SurfaceSamples m;
  ASSERT_TRUE(mg::samples_to_message(samples(), h, &m).ok());
  m.header().request_id("");
  mg::SurfaceSamples back;
  EXPECT_EQ(mg::samples_from_message(m, &h, &back).code(), mg::StatusCode::kInvalidInput);
}

TEST(MessageConversion, CandidatesRoundTrip) {
  msg::GraspCandidates m;
  ASSERT_TRUE(mg::candidates_to_message(candidates(), header(), &m).ok());
  mg::MessageHeader h;
  mg::CandidateList back;
  const mg::Status s = mg::candidates_from_message(m, &h, &back);
  ASSERT_TRUE(s.ok()) << s.to_string();
  ASSERT_EQ(back.candidates.size(), 3u);
  EXPECT_EQ(back.generated, 5u);
  EXPECT_EQ(back.filtered_by_size, 2u);
  const mg::GraspCandidate& c = back.candidates[2];
  EXPECT_EQ(c.id, 2u);
  EXPECT_EQ(c.approach_O, Eigen::Vector3d(0.0, 1.0, -3.0));
  EXPECT_EQ(c.roll, 0.5 * M_PI);
  EXPECT_EQ(c.heuristic, mg::Heuristic::kTopBottom);
  EXPECT_EQ(back.candidates[1].preshape, "power");
  EXPECT_EQ(c.clusters, (std::vector<int>{1, 2}));
}

TEST(MessageConversion, CandidatesWithGapInIdsAreRejected) {
  msg::GraspCandidates m;
  ASSERT_TRUE(mg::candidates_to_message(candidates(), header(), &m).ok());
  m.candidates()[1].candidate_id(5);
  mg::MessageHeader h;
  mg::CandidateList back;
  EXPECT_EQ(mg::candidates_from_message(m, &h, &back).code(), mg::StatusCode::kInvalidInput);
}

TEST(MessageConversion, CandidateWithZeroApproachIsRejected) {
  msg::GraspCandidates m;
  ASSERT_TRUE(mg::candidates_to_message(candidates(), header(), &m).ok());
  m.candidates()[0].approach(msg::Vector3());
  mg::MessageHeader h;
  mg::CandidateList back;
  EXPECT_EQ(mg::candidates_from_message(m, &h, &back).code(), mg::StatusCode::kInvalidInput);
}

TEST(MessageConversion, CandidateWithUnknownHeuristicIsRejected) {
  msg::GraspCandidates m;
  ASSERT_TRUE(mg::candidates_to_message(candidates(), header(), &m).ok());
  m.candidates()[0].heuristic(99);
  mg::MessageHeader h;
  mg::CandidateList back;
  EXPECT_EQ(mg::candidates_from_message(m, &h, &back).code(), mg::StatusCode::kInvalidInput);
}

TEST(MessageConversion, GraspResultRoundTripKeepsEveryEvaluationField) {
  msg::GraspResult m;
  const mg::GraspRecord g = outcome();
  ASSERT_TRUE(mg::grasp_result_to_message(4, g, &m).ok());
  std::uint32_t id = 0;
  mg::GraspRecord back;
  const mg::Status s = mg::grasp_result_from_message(m, &id, &back);
  ASSERT_TRUE(s.ok()) << s.to_string();
  EXPECT_EQ(id, 4u);
  EXPECT_EQ(back.hand_pose.position, g.hand_pose.position);
  EXPECT_EQ(back.hand_pose.rotation.coeffs(), g.hand_pose.rotation.coeffs());
  EXPECT_EQ(back.pregrasp_pose.position, g.pregrasp_pose.position);
  EXPECT_EQ(back.joints, g.joints);
  EXPECT_TRUE(back.touches_support);
  ASSERT_EQ(back.contacts.size(), 1u);
  EXPECT_EQ(back.contacts[0].link, "index_distal");
  EXPECT_EQ(back.epsilon, 0.0123);
  EXPECT_EQ(back.epsilon_linf, 0.0456);
  EXPECT_EQ(back.volume, 1e-9);
}

TEST(MessageConversion, GraspResultWithNonUnitQuaternionIsRejected) {
  msg::GraspResult m;
  ASSERT_TRUE(mg::grasp_result_to_message(0, outcome(), &m).ok());
  m.x_oh().orientation().w(2.0);
  std::uint32_t id = 0;
  mg::GraspRecord back;
  EXPECT_EQ(mg::grasp_result_from_message(m, &id, &back).code(), mg::StatusCode::kInvalidInput);
}

TEST(MessageConversion, GraspResultWithMoreJointNamesThanValuesIsRejected) {
  msg::GraspResult m;
  ASSERT_TRUE(mg::grasp_result_to_message(0, outcome(), &m).ok());
  m.joint_values().pop_back();
  std::uint32_t id = 0;
  mg::GraspRecord back;
  EXPECT_EQ(mg::grasp_result_from_message(m, &id, &back).code(), mg::StatusCode::kInvalidInput);
}

TEST(MessageConversion, FailedGraspResultIsReportedAsInternal) {
  msg::GraspResult m;
  ASSERT_TRUE(mg::grasp_result_to_message(0, outcome(), &m).ok());
  m.status(static_cast<std::uint8_t>(mg::StatusCode::kInternal));
  m.diagnostic("simulation diverged");
  std::uint32_t id = 0;
  mg::GraspRecord back;
  const mg::Status s = mg::grasp_result_from_message(m, &id, &back);
  EXPECT_EQ(s.code(), mg::StatusCode::kInternal);
  EXPECT_NE(s.message().find("simulation diverged"), std::string::npos);
}

/// The message of a default request for the built-in salt can.
msg::ObjectRequest salt_can_request() {
  mg::PlanRequest r;
  r.header = header();
  r.options.object = "salt_can";
  msg::ObjectRequest m;
  EXPECT_TRUE(mg::request_to_message(r, &m).ok());
  return m;
}

TEST(MessageConversion, RequestRoundTripKeepsOptionsExactly) {
  mg::PlanRequest r;
  r.header = header();
  r.options.object = "salt_can";
  r.options.resolution = 0.1 + 0.2;  // Not representable in short decimal form.
  r.options.d_back = {0.0, 1.0 / 3.0 * 0.1};
  r.options.planner = mg::PlannerKind::kGrid;
  r.options.seed = 0x1234567890ull;
  r.options.left_hand = true;
  r.options.jitter = false;
  r.options.cone_edges = 6;
  r.options.approach_axis = mg::ApproachConvention::kGraspCenterPoint;
  r.options.map_smoothing = 7;
  r.options.rest_against_thumb = false;
  r.options.thumb_clearance = 0.1 / 3.0;
  r.options.choose_thumb_side = false;
  r.options.star_symmetry_over_adjacent_planes = false;
  r.options.end_face_limit = false;
  r.options.long_axis_slicing = false;
  r.options.pinch_thin_objects = false;
  r.options.flat_top_grasps = false;
  r.options.support_obstacle = true;
  r.options.support_lift = 0.1 / 7.0;
  msg::ObjectRequest m;
  ASSERT_TRUE(mg::request_to_message(r, &m).ok());
  EXPECT_EQ(m.source_kind(), msg::ObjectRequest_Constants::SOURCE_BUILTIN);
  mg::PlanRequest back;
  const mg::Status s = mg::request_from_message(m, &back);
  ASSERT_TRUE(s.ok()) << s.to_string();
  EXPECT_EQ(back.options.object, "salt_can");
  ASSERT_TRUE(back.options.resolution.has_value());
  EXPECT_EQ(*back.options.resolution, 0.1 + 0.2);
  EXPECT_EQ(back.options.d_back, r.options.d_back);
  EXPECT_EQ(back.options.planner, mg::PlannerKind::kGrid);
  EXPECT_EQ(back.options.seed, 0x1234567890ull);
  EXPECT_TRUE(back.options.left_hand);
  EXPECT_FALSE(back.options.jitter);
  EXPECT_EQ(back.options.cone_edges, 6);
  EXPECT_EQ(back.options.approach_axis, mg::ApproachConvention::kGraspCenterPoint);
  EXPECT_EQ(back.options.map_smoothing, 7);
  EXPECT_FALSE(back.options.rest_against_thumb);
  EXPECT_EQ(back.options.thumb_clearance, 0.1 / 3.0);
  EXPECT_FALSE(back.options.choose_thumb_side);
  EXPECT_FALSE(back.options.star_symmetry_over_adjacent_planes);
  EXPECT_FALSE(back.options.end_face_limit);
  EXPECT_FALSE(back.options.long_axis_slicing);
  EXPECT_FALSE(back.options.pinch_thin_objects);
  EXPECT_FALSE(back.options.flat_top_grasps);
  EXPECT_TRUE(back.options.support_obstacle);
  EXPECT_EQ(back.options.support_lift, 0.1 / 7.0);
  EXPECT_FALSE(back.options.d_thresh.has_value());
}

TEST(MessageConversion, RequestWithUnknownApproachAxisIsRejected) {
  msg::ObjectRequest m = salt_can_request();
  bool found = false;
  for (auto& p : m.parameters()) {
    if (p.name().to_string() != "approach_axis") continue;
    p.value() = "sideways";
    found = true;
  }
  ASSERT_TRUE(found);
  mg::PlanRequest back;
  const mg::Status s = mg::request_from_message(m, &back);
  EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("approach_axis"), std::string::npos) << s.message();
}

TEST(MessageConversion, InlineMeshRoundTrip) {
  mg::PlanRequest r;
  r.header = header();
  r.options.object = "/data/box.obj";
  r.has_inline_mesh = true;
  r.mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  r.mesh.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  r.warnings = {"flipped 1 face"};
  msg::ObjectRequest m;
  ASSERT_TRUE(mg::request_to_message(r, &m).ok());
  EXPECT_EQ(m.source_kind(), msg::ObjectRequest_Constants::SOURCE_MESH);
  mg::PlanRequest back;
  ASSERT_TRUE(mg::request_from_message(m, &back).ok());
  EXPECT_TRUE(back.has_inline_mesh);
  EXPECT_EQ(back.mesh.vertices, r.mesh.vertices);
  EXPECT_EQ(back.mesh.faces, r.mesh.faces);
  EXPECT_EQ(back.warnings, r.warnings);
}

TEST(MessageConversion, InlineOctomapRoundTripsInOctomapServersLayout) {
  mg::PlanRequest r;
  r.header = header();
  r.options.object = "/data/scan.bt";
  r.has_inline_octomap = true;
  r.octomap.binary = true;
  r.octomap.id = "OcTree";
  r.octomap.resolution = 0.005;
  r.octomap.data = std::string("\x00\xff\x7f\x80 bytes", 10);
  msg::ObjectRequest m;
  ASSERT_TRUE(mg::request_to_message(r, &m).ok());
  EXPECT_EQ(m.source_kind(), msg::ObjectRequest_Constants::SOURCE_OCTOMAP);
  EXPECT_TRUE(m.octomap().binary());
  EXPECT_EQ(m.octomap().id().to_string(), "OcTree");
  EXPECT_EQ(m.octomap().resolution(), 0.005);
  ASSERT_EQ(m.octomap().data().size(), 10u);
  EXPECT_EQ(m.octomap().data()[1], static_cast<std::int8_t>(-1));
  mg::PlanRequest back;
  ASSERT_TRUE(mg::request_from_message(m, &back).ok());
  EXPECT_TRUE(back.has_inline_octomap);
  EXPECT_FALSE(back.has_inline_mesh);
  EXPECT_EQ(back.octomap.data, r.octomap.data);
  EXPECT_EQ(back.octomap.id, "OcTree");
  EXPECT_EQ(back.octomap.resolution, 0.005);
  EXPECT_TRUE(back.octomap.binary);
  // Empty data and a non-positive resolution are rejected before any parsing.
  m.octomap().resolution(-1.0);
  mg::Status s = mg::request_from_message(m, &back);
  EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("resolution"), std::string::npos) << s.message();
  m.octomap().resolution(0.005);
  m.octomap().data().clear();
  s = mg::request_from_message(m, &back);
  EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("no data"), std::string::npos) << s.message();
}

TEST(MessageConversion, InlineMeshWithIndexOutOfRangeIsRejected) {
  mg::PlanRequest r;
  r.header = header();
  r.options.object = "box.obj";
  r.has_inline_mesh = true;
  r.mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  r.mesh.faces = {{0, 1, 2}};
  msg::ObjectRequest m;
  ASSERT_TRUE(mg::request_to_message(r, &m).ok());
  m.mesh().triangles()[2] = 3;
  mg::PlanRequest back;
  const mg::Status s = mg::request_from_message(m, &back);
  EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("vertex 3"), std::string::npos) << s.message();
}

TEST(MessageConversion, RequestWithUnknownParameterIsRejected) {
  msg::ObjectRequest m = salt_can_request();
  msg::Parameter p;
  p.name("warp_factor");
  p.value("9");
  m.parameters().push_back(p);
  mg::PlanRequest back;
  const mg::Status s = mg::request_from_message(m, &back);
  EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("warp_factor"), std::string::npos);
}

TEST(MessageConversion, RequestWithOutOfRangeOptionIsRejected) {
  msg::ObjectRequest m = salt_can_request();
  for (auto& p : m.parameters()) {
    if (p.name().to_string() == "friction") p.value("-1");
  }
  mg::PlanRequest back;
  EXPECT_EQ(mg::request_from_message(m, &back).code(), mg::StatusCode::kInvalidInput);
}

TEST(MessageConversion, RequestWithUnknownSourceKindIsRejected) {
  msg::ObjectRequest m = salt_can_request();
  m.source_kind(42);
  mg::PlanRequest back;
  EXPECT_EQ(mg::request_from_message(m, &back).code(), mg::StatusCode::kInvalidInput);
}

TEST(MessageConversion, CustomHandFileCannotTravel) {
  mg::PlanRequest r;
  r.header = header();
  r.options.object = "salt_can";
  r.options.hand_urdf = "/tmp/hand.urdf";
  msg::ObjectRequest m;
  EXPECT_EQ(mg::request_to_message(r, &m).code(), mg::StatusCode::kInvalidInput);
}

TEST(MessageConversion, MedialAxisWithNegativeRadiusIsRejected) {
  mg::MedialAxis axis;
  axis.centers = {{0, 0, 0}, {0, 0, 0.1}};
  axis.radii = {0.01, 0.02};
  axis.object_angles = {1.0, 2.0};
  msg::MedialAxis m;
  ASSERT_TRUE(mg::medial_axis_to_message(axis, header(), &m).ok());
  mg::MessageHeader h;
  mg::MedialAxis back;
  ASSERT_TRUE(mg::medial_axis_from_message(m, &h, &back).ok());
  EXPECT_EQ(back.size(), 2u);
  m.radii()[1] = -0.5f;
  EXPECT_EQ(mg::medial_axis_from_message(m, &h, &back).code(), mg::StatusCode::kInvalidInput);
}

TEST(MessageConversion, SliceSummaryCountsClustersByStructure) {
  msg::SliceStructures m;
  mg::header_to_message(header(), &m.header());
  for (int k = 0; k < 2; ++k) {
    msg::SlicePlane plane;
    plane.index(k);
    plane.normal_o().z(1.0);
    msg::SliceCluster circle;
    circle.structure(msg::SliceCluster_Constants::STRUCTURE_CIRCLE);
    plane.clusters().push_back(circle);
    msg::SliceCluster unknown;
    unknown.structure(msg::SliceCluster_Constants::STRUCTURE_UNKNOWN);
    if (k == 1) plane.clusters().push_back(unknown);
    m.planes().push_back(plane);
  }
  mg::MessageHeader h;
  mg::SliceSummary summary;
  ASSERT_TRUE(mg::slices_from_message(m, &h, &summary).ok());
  EXPECT_EQ(summary.slices, 2);
  EXPECT_EQ(summary.clusters.at("circle"), 2);
  EXPECT_EQ(summary.clusters.at("unclassified"), 1);
  m.planes()[0].clusters()[0].structure(17);
  EXPECT_EQ(mg::slices_from_message(m, &h, &summary).code(), mg::StatusCode::kInvalidInput);
}

TEST(MessageConversion, PlannerStatusRoundTripAndBadState) {
  mg::PlannerStatusInfo info;
  info.header = header();
  info.state = mg::PlannerState::kFailed;
  info.stage = "sampling";
  info.errors = {"invalid_input: bad"};
  msg::PlannerStatus m;
  mg::status_to_message(info, &m);
  mg::PlannerStatusInfo back;
  ASSERT_TRUE(mg::status_from_message(m, &back).ok());
  EXPECT_EQ(back.state, mg::PlannerState::kFailed);
  EXPECT_EQ(back.errors, info.errors);
  m.state(9);
  EXPECT_EQ(mg::status_from_message(m, &back).code(), mg::StatusCode::kInvalidInput);
}
