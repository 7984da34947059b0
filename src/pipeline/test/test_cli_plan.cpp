// End-to-end tests of `medial_grasp plan`, `table` and `render` on the paper's objects.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "medial_grasp/interfaces/sanitizer_build.hpp"
#include "medial_grasp/pipeline/result_json.hpp"
#include "png_check.hpp"
#include "reference_epsilon.hpp"

namespace fs = std::filesystem;
namespace mg = medial_grasp;
using Json = nlohmann::json;
using test_support::run_cli;

namespace {

class CliPlan : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dir_ = test_support::make_temp_dir("cli_plan"); }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path CliPlan::dir_;

// Removes what legitimately differs between runs: wall times.
Json without_timing(Json doc) {
  doc.erase("timing_s");
  for (auto& g : doc["grasps"]) g.erase("time_ms");
  return doc;
}

Json load_json(const fs::path& p) {
  std::ifstream in(p);
  return Json::parse(in);
}

TEST_F(CliPlan, EveryPaperObjectWritesAValidResult) {
  // The sanitizer build plans at 2 cm (eight plans at the paper's 1 cm take ~10 CPU-minutes there).
  const std::string resolution = mg::kAddressSanitized ? " --resolution 0.02" : "";
  for (const char* object : {"bread_box", "prismatic_box", "salt_can", "detergent", "spray", "cup", "pitcher",
                             "salad_bowl"}) {
    const std::string out = std::string(object) + ".json";
    const auto r = run_cli(std::string("plan ") + object + " --quiet --out " + out + resolution, dir_);
    ASSERT_EQ(r.code, 0) << object << "\n" << r.err;
    mg::PlanResult result;
    const mg::Status s = mg::read_result_file((dir_ / out).string(), &result);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(result.object.name, object);
    EXPECT_EQ(result.planner, "medial");
    EXPECT_EQ(result.hand, "armar3_right");
    EXPECT_GT(result.counts.candidates, 0) << object;
    EXPECT_EQ(result.counts.candidates, result.counts.evaluated);
    EXPECT_EQ(static_cast<std::size_t>(result.counts.evaluated), result.grasps.size());
    EXPECT_GE(result.counts.generated, result.counts.candidates);
    EXPECT_NEAR(result.params.at("friction"), 0.5, 0.0);
    EXPECT_NEAR(result.params.at("resolution"),
                mg::kAddressSanitized || std::string(object) == "salad_bowl" ? 0.02 : 0.01, 1e-12);
    EXPECT_NEAR(result.params.at("d_cut"), 5.0 * result.params.at("resolution"), 1e-12);
    EXPECT_NE(r.out.find("force closure"), std::string::npos);
  }
}

// --approach-axis gcp: every hand pose has the model's gcp axis along its approach direction, the
// file says so, and the default stays the palm normal.
TEST_F(CliPlan, ApproachAxisOption) {
  ASSERT_EQ(run_cli("plan cup --quiet --resolution 0.02 --approach-axis gcp --out gcp.json", dir_).code, 0);
  ASSERT_EQ(run_cli("plan cup --quiet --resolution 0.02 --out palm.json", dir_).code, 0);
  const Json gcp = load_json(dir_ / "gcp.json"), palm = load_json(dir_ / "palm.json");
  EXPECT_EQ(gcp["approach_axis"], "gcp");
  EXPECT_EQ(palm["approach_axis"], "palm_normal");
  // The counts may differ: heuristic 7 compares with the ball measured under each convention.
  ASSERT_GT(gcp["grasps"].size(), 0u);
  ASSERT_GT(palm["grasps"].size(), 0u);
  const Eigen::Vector3d a_gcp(-std::sqrt(0.5), 0.0, std::sqrt(0.5)), a_palm(-1.0, 0.0, 0.0);
  auto axis_error = [](const Json& g, const Eigen::Vector3d& a_H) {
    const auto& q = g["hand_pose"]["quaternion_wxyz"];
    const Eigen::Quaterniond R(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
    const Eigen::Vector3d Pd(g["approach"][0].get<double>(), g["approach"][1].get<double>(),
                             g["approach"][2].get<double>());
    return (R * a_H - Pd.normalized()).norm();
  };
  for (std::size_t i = 0; i < gcp["grasps"].size(); ++i) EXPECT_LT(axis_error(gcp["grasps"][i], a_gcp), 1e-6) << i;
  for (std::size_t i = 0; i < palm["grasps"].size(); ++i) EXPECT_LT(axis_error(palm["grasps"][i], a_palm), 1e-6) << i;
}

TEST_F(CliPlan, SameSeedSameResultWhateverTheThreadCount) {
  ASSERT_EQ(run_cli("plan cup --quiet --resolution 0.02 --seed 5 --jobs 1 --out a.json", dir_).code, 0);
  ASSERT_EQ(run_cli("plan cup --quiet --resolution 0.02 --seed 5 --jobs 2 --out b.json", dir_).code, 0);
  const Json a = load_json(dir_ / "a.json"), b = load_json(dir_ / "b.json");
  EXPECT_GT(a["grasps"].size(), 0u);
  EXPECT_EQ(without_timing(a), without_timing(b));
}

TEST_F(CliPlan, EpsilonIsRecomputableFromTheFile) {
  // The baseline's 7904 candidates at 1 cm take minutes: its rays 4 cm apart give ~500, all evaluated.
  // The sanitizer build samples at 2 cm and spaces the baseline's rays 6 cm apart.
  for (const char* planner : {"medial", "surface-normal"}) {
    const std::string out = std::string("eps_") + planner + ".json";
    const bool baseline = std::string(planner) == "surface-normal";
    const std::string sizes = mg::kAddressSanitized ? (baseline ? " --baseline-spacing 0.06" : " --resolution 0.02")
                                                    : (baseline ? " --baseline-spacing 0.04" : "");
    const auto r = run_cli(std::string("plan salt_can --quiet --planner ") + planner + " --out " + out + sizes, dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    const Json doc = load_json(dir_ / out);
    const auto vec = [](const Json& v) { return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>()); };
    const Eigen::Vector3d com = vec(doc["object"]["center_of_mass"]);
    const double r_max = doc["object"]["max_radius"].get<double>();
    const double mu = doc["params"]["friction"].get<double>();
    const int edges = doc["params"]["cone_edges"].get<int>();
    std::size_t fc = 0;
    for (const Json& g : doc["grasps"]) {
      std::vector<reference::Contact> contacts;
      for (const Json& c : g["contacts"]) contacts.push_back({vec(c["position"]), vec(c["normal"])});
      const double eps = reference::epsilon(contacts, com, r_max, mu, edges);
      ASSERT_NEAR(g["epsilon"].get<double>(), eps, 1e-6) << planner << " grasp " << g["id"];
      EXPECT_EQ(g["force_closure"].get<bool>(), eps > 1e-9) << planner << " grasp " << g["id"];
      fc += g["force_closure"].get<bool>() ? 1 : 0;
    }
    EXPECT_GT(fc, 0u) << planner << ": no force-closure grasp on the salt can";
  }
}

TEST_F(CliPlan, ImageAndRenderViews) {
  ASSERT_EQ(run_cli("plan salt_can --quiet --resolution 0.02 --geometry --out g.json --image g7.png", dir_).code, 0);
  auto png = test_support::summarise_png((dir_ / "g7.png").string());
  ASSERT_TRUE(png.ok);
  EXPECT_EQ(png.width, 1024);
  EXPECT_EQ(png.height, 768);
  EXPECT_GT(png.non_white, 10000u);
  EXPECT_GT(png.blueish, 100u);
  for (const char* view : {"fig1", "fig2", "fig7"}) {
    const std::string out = std::string(view) + ".png";
    const auto r = run_cli(std::string("render g.json --view ") + view + " --width 800 --height 600 --out " + out, dir_);
    ASSERT_EQ(r.code, 0) << view << r.err;
    png = test_support::summarise_png((dir_ / out).string());
    ASSERT_TRUE(png.ok);
    EXPECT_EQ(png.width, 800);
    EXPECT_EQ(png.height, 600);
    EXPECT_GT(png.non_white, 5000u) << view;
    EXPECT_GT(png.colors, 30u) << view;
  }
  // Without --geometry the file has no medial axis: fig1 says so.
  ASSERT_EQ(run_cli("plan salt_can --quiet --resolution 0.02 --out plain.json", dir_).code, 0);
  const auto r = run_cli("render plain.json --view fig1 --out none.png", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--geometry"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "none.png"));
}

TEST_F(CliPlan, TableOnTwoObjects) {
  const fs::path out = dir_ / "table";
  fs::create_directories(out);
  // A time budget per plan keeps the test short; stopped rows keep their counts and say "timeout".
  const auto r = run_cli("table --quiet --objects salt_can cup --planners medial surface-normal --time-budget 4 "
                         "--out table", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream csv(out / "table.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "object,planner,status,candidates,force_closure,fc_percent,paper_candidates,paper_fc_percent,"
            "fc_per_cpu_second,cpu_seconds,wall_seconds,distinct_force_closure,time_to_10_fc_s,median_epsilon,"
            "robust_top_fc,robust_top_count,views,clear_fc_percent");
  std::vector<std::string> lines;
  for (std::string line; std::getline(csv, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].rfind("salt_can,medial,", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(",2144,96.9,"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[1].rfind("salt_can,surface-normal,", 0), 0u) << lines[1];
  EXPECT_NE(lines[1].find(",7904,45.7,"), std::string::npos) << lines[1];
  EXPECT_EQ(lines[2].rfind("cup,medial,", 0), 0u) << lines[2];
  EXPECT_NE(lines[2].find(",1428,59.5,"), std::string::npos) << lines[2];
  EXPECT_EQ(lines[3].rfind("cup,surface-normal,", 0), 0u) << lines[3];
  for (const std::string& line : lines) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 17) << line;
    EXPECT_TRUE(line.find(",ok,") != std::string::npos || line.find(",timeout,") != std::string::npos) << line;
    // FC clear of the support (the last column) is part of FC (the sixth).
    std::vector<std::string> fields;
    std::stringstream split(line);
    for (std::string f; std::getline(split, f, ',');) fields.push_back(f);
    ASSERT_EQ(fields.size(), 18u) << line;
    EXPECT_LE(std::stod(fields.back()), std::stod(fields[5])) << line;
  }
  const std::string md = test_support::read_text(out / "table.md");
  EXPECT_NE(md.find("| object | planner | candidates | FC % | FC clear % | paper candidates | paper FC % |"), std::string::npos);
  EXPECT_NE(md.find("| cup | medial |"), std::string::npos);
}

TEST_F(CliPlan, TimeBudgetGivesAPartialResult) {
  const auto r = run_cli("plan salt_can --quiet --planner surface-normal --time-budget 0.5 --out partial.json", dir_);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("time budget"), std::string::npos) << r.err;
  mg::PlanResult result;
  const mg::Status s = mg::read_result_file((dir_ / "partial.json").string(), &result);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(result.status, mg::StatusCode::kTimeout);
  EXPECT_LT(result.counts.evaluated, result.counts.candidates);
}

}  // namespace
