#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "medial_grasp/pipeline/atomic_file.hpp"
#include "medial_grasp/pipeline/result_json.hpp"
#include "scratch_dir.hpp"
#include "synthetic_result.hpp"

namespace mg = medial_grasp;
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

mg::Status parse(const Json& doc) {
  mg::PlanResult out;
  return mg::result_from_json(doc.dump(), "doc.json", &out);
}

TEST(ResultJson, WritesTheDocumentedSchema) {
  const Json doc = Json::parse(mg::result_to_json(test_support::synthetic_result(false)));
  EXPECT_EQ(doc["schema"], "medial_grasp/result/1");
  for (const char* key : {"object", "planner", "hand", "params", "timing_s", "counts", "grasps"}) {
    EXPECT_TRUE(doc.contains(key)) << key;
  }
  for (const char* key : {"name", "source", "bbox_min", "bbox_max", "center_of_mass", "center_of_mass_kind",
                          "max_radius", "triangles", "warnings"}) {
    EXPECT_TRUE(doc["object"].contains(key)) << key;
  }
  for (const char* key : {"load", "sampling", "medial_axis", "slices", "candidates", "evaluation", "total"}) {
    EXPECT_TRUE(doc["timing_s"].contains(key)) << key;
  }
  for (const char* key : {"samples", "medial_points", "slices", "clusters", "generated", "filtered_by_size",
                          "candidates", "evaluated", "force_closure"}) {
    EXPECT_TRUE(doc["counts"].contains(key)) << key;
  }
  const Json& g = doc["grasps"][0];
  for (const char* key : {"id", "heuristic", "approach", "target", "roll", "preshape", "d_back", "hand_pose",
                          "pregrasp_pose", "joints", "touches_support", "contacts", "force_closure", "epsilon",
                          "epsilon_linf", "volume", "robust", "time_ms"}) {
    EXPECT_TRUE(g.contains(key)) << key;
  }
  EXPECT_EQ(g["hand_pose"]["quaternion_wxyz"].size(), 4u);
  EXPECT_EQ(g["robust"]["fc_rate"], 0.85);
  EXPECT_TRUE(doc["grasps"][1]["robust"].is_null());
  EXPECT_EQ(doc["counts"]["candidates"], 3);
  EXPECT_FALSE(doc.contains("geometry"));
}

TEST(ResultJson, RoundTripsExactly) {
  for (bool geometry : {false, true}) {
    const mg::PlanResult r = test_support::synthetic_result(geometry);
    const std::string text = mg::result_to_json(r);
    mg::PlanResult back;
    const mg::Status s = mg::result_from_json(text, "x.json", &back);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(mg::result_to_json(back), text);
    EXPECT_EQ(back.grasps.size(), 3u);
    EXPECT_DOUBLE_EQ(back.grasps[2].epsilon, r.grasps[2].epsilon);
    EXPECT_EQ(back.geometry.faces.size(), geometry ? 12u : 0u);
    EXPECT_EQ(back.geometry.slices.size(), geometry ? 1u : 0u);
  }
}

TEST(ResultJson, RejectsInvalidDocuments) {
  const Json good = Json::parse(mg::result_to_json(test_support::synthetic_result(true)));
  ASSERT_TRUE(parse(good).ok());
  struct Case {
    const char* what;
    Json doc;
    const char* expected;
  };
  std::vector<Case> cases;
  Json d = good;
  d["schema"] = "medial_grasp/result/2";
  cases.push_back({"schema", d, "schema"});
  d = good;
  d["object"].erase("max_radius");
  cases.push_back({"missing key", d, "max_radius"});
  d = good;
  d["grasps"][1]["approach"] = Json::array({1, 2});
  cases.push_back({"short vector", d, "grasps[1].approach"});
  d = good;
  d["grasps"][0]["contacts"][0]["normal"] = Json::array({0, 0, 2});
  cases.push_back({"non-unit normal", d, "grasps[0].contacts[0].normal"});
  d = good;
  d["counts"]["evaluated"] = 4;
  cases.push_back({"count mismatch", d, "counts.evaluated"});
  d = good;
  d["counts"]["force_closure"] = 3;
  cases.push_back({"fc count", d, "counts.force_closure"});
  d = good;
  d["grasps"][2]["id"] = 7;
  cases.push_back({"id order", d, "grasps[2].id"});
  d = good;
  d["planner"] = "random";
  cases.push_back({"planner", d, "planner"});
  d = good;
  d["geometry"]["mesh"]["faces"][0] = Json::array({0, 1, 99});
  cases.push_back({"face index", d, "geometry.mesh.faces[0]"});
  d = good;
  d["grasps"][0]["hand_pose"]["quaternion_wxyz"] = Json::array({1, 1, 0, 0});
  cases.push_back({"quaternion", d, "quaternion_wxyz"});
  d = good;
  d["top"] = Json::array({5});
  cases.push_back({"top", d, "top"});
  d = good;
  d["approach_axis"] = "sideways";
  cases.push_back({"approach axis", d, "approach_axis"});
  for (const Case& c : cases) {
    const mg::Status s = parse(c.doc);
    EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput) << c.what;
    EXPECT_NE(s.message().find(c.expected), std::string::npos) << c.what << ": " << s.message();
    EXPECT_NE(s.message().find("doc.json"), std::string::npos) << c.what;
  }
  mg::PlanResult out;
  const mg::Status syntax = mg::result_from_json("{\"schema\": ", "broken.json", &out);
  EXPECT_EQ(syntax.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(syntax.message().find("broken.json"), std::string::npos);
  EXPECT_EQ(mg::result_from_json("[1, 2]", "array.json", &out).code(), mg::StatusCode::kInvalidInput);
}

TEST(ResultJson, NumberOutOfRangeIsInvalidInputNotACrash) {
  // Found by fuzz_result_json (2026-12-22): nlohmann reports an overflowing number as out_of_range
  // 406, not as a parse error; it escaped and terminated the program.
  std::string text = mg::result_to_json(test_support::synthetic_result(true));
  const std::size_t at = text.find("\"max_radius\": ");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 14, "0.03E77546");
  mg::PlanResult out;
  mg::Status s;
  EXPECT_NO_THROW(s = mg::result_from_json(text, "huge.json", &out));
  EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("'huge.json' is not valid JSON"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("number overflow"), std::string::npos) << s.message();
}

TEST(ResultJson, PartialResultsNeedATimeoutStatus) {
  mg::PlanResult r = test_support::synthetic_result(false);
  r.counts.candidates = 10;  // 3 of 10 evaluated
  mg::PlanResult back;
  EXPECT_EQ(mg::result_from_json(mg::result_to_json(r), "p.json", &back).code(), mg::StatusCode::kInvalidInput);
  r.status = mg::StatusCode::kTimeout;
  r.status_message = "time budget ran out";
  const mg::Status s = mg::result_from_json(mg::result_to_json(r), "p.json", &back);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(back.status, mg::StatusCode::kTimeout);
}

TEST(ResultJson, WriterRefusesNonFiniteNumbers) {
  mg::PlanResult r = test_support::synthetic_result(false);
  r.grasps[0].epsilon = std::nan("");
  EXPECT_THROW(mg::result_to_json(r), std::invalid_argument);
  const test_support::ScratchDir scratch("result_json_nan");
  const fs::path path = scratch.path() / "nan.json";
  EXPECT_EQ(mg::write_result_file(path.string(), r).code(), mg::StatusCode::kInternal);
  EXPECT_FALSE(fs::exists(path));
}

TEST(ResultFile, WritesAtomicallyAndReadsBack) {
  const test_support::ScratchDir scratch("result_file");
  const fs::path& dir = scratch.path();
  const fs::path path = dir / "r.json";
  ASSERT_TRUE(mg::write_result_file(path.string(), test_support::synthetic_result(true)).ok());
  mg::PlanResult back;
  ASSERT_TRUE(mg::read_result_file(path.string(), &back).ok());
  EXPECT_EQ(back.object.name, "cube");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.path().filename().string().find(".tmp.") == std::string::npos ? 1 : 100;
  EXPECT_EQ(files, 1u) << "temporary file left behind";
  EXPECT_EQ(mg::read_result_file((dir / "missing.json").string(), &back).code(), mg::StatusCode::kIoError);
  EXPECT_EQ(mg::read_result_file(dir.string(), &back).code(), mg::StatusCode::kIoError);
}

TEST(AtomicFile, FailureLeavesTheOldFileAndNoTemporary) {
  const test_support::ScratchDir scratch("atomic_file");
  const fs::path& dir = scratch.path();
  const fs::path path = dir / "keep.txt";
  ASSERT_TRUE(mg::write_file_atomically(path.string(), "old").ok());
  const mg::Status s = mg::write_file_atomically_with(path.string(), [](const std::string& temp) {
    std::ofstream(temp) << "half";
    return mg::Status(mg::StatusCode::kIoError, "producer failed");
  });
  EXPECT_FALSE(s.ok());
  std::ifstream in(path);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  EXPECT_EQ(mg::write_file_atomically((dir / "no_such_dir" / "x").string(), "x").code(), mg::StatusCode::kIoError);
}

}  // namespace
