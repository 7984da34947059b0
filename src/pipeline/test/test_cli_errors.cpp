// Command-line behaviour that needs no planning: help, and bad input or options rejected with
// `error:`, exit status 2 and no output file.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cli_runner.hpp"

namespace fs = std::filesystem;
using test_support::run_cli;

namespace {

class CliErrors : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test_support::make_temp_dir("cli_errors"); }
  void TearDown() override { fs::remove_all(dir_); }
  // Expects exit 2, a message starting with "error:" that contains `names`, and no out.json.
  void expect_usage_error(const std::string& args, const std::string& names) {
    const auto r = run_cli(args, dir_);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("error:", 0), 0u) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(names), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out.json")) << args;
    EXPECT_FALSE(fs::exists(dir_ / "out.png")) << args;
    for (const auto& e : fs::directory_iterator(dir_)) {
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "left " << e.path();
    }
  }
  fs::path dir_;
};

TEST_F(CliErrors, HelpOnEverySubcommand) {
  for (const char* sub : {"plan", "table", "scan", "render", "bench"}) {
    const auto r = run_cli(std::string(sub) + " --help", dir_);
    EXPECT_EQ(r.code, 0) << sub << r.err;
    EXPECT_NE(r.out.find("--"), std::string::npos) << sub;
  }
  const auto plan = run_cli("plan --help", dir_);
  for (const char* option : {"--planner", "--hand", "--left", "--resolution", "--friction", "--units", "--up",
                             "--jobs", "--top", "--out", "--image", "--seed", "--quiet", "--k1", "--k2", "--k3",
                             "--d-thresh", "--d-cut", "--slice-spacing", "--d-back", "--rolls", "--time-budget",
                             "--geometry", "--views", "--scan-voxel"}) {
    EXPECT_NE(plan.out.find(option), std::string::npos) << option;
  }
  EXPECT_NE(plan.out.find("0.5"), std::string::npos) << "friction default shown";
  const auto top = run_cli("--help", dir_);
  EXPECT_EQ(top.code, 0);
  for (const char* sub : {"plan", "table", "scan", "render", "bench"}) EXPECT_NE(top.out.find(sub), std::string::npos);
}

TEST_F(CliErrors, MissingFile) { expect_usage_error("plan no_such_mesh.obj --out out.json --image out.png", "no_such_mesh.obj"); }

TEST_F(CliErrors, MalformedMesh) {
  std::ofstream(dir_ / "broken.obj") << "v 0 0 0\nv 1 0 nan\nf 1 2 7\ngarbage\n";
  expect_usage_error("plan broken.obj --out out.json --image out.png --quiet", "broken.obj");
  std::ofstream(dir_ / "empty.stl");
  expect_usage_error("plan empty.stl --out out.json --quiet", "empty.stl");
}

TEST_F(CliErrors, UnknownOption) { expect_usage_error("plan salt_can --out out.json --frobnicate 3", "--frobnicate"); }

TEST_F(CliErrors, NegativeResolution) {
  expect_usage_error("plan salt_can --out out.json --resolution=-0.01", "--resolution");
  expect_usage_error("plan salt_can --out out.json --resolution -0.01", "--resolution");
}

TEST_F(CliErrors, BadValues) {
  expect_usage_error("plan salt_can --out out.json --planner magic", "--planner");
  expect_usage_error("plan salt_can --out out.json --units furlong", "--units");
  expect_usage_error("plan salt_can --out out.json --up w", "--up");
  expect_usage_error("plan salt_can --out out.json --approach-axis thumb", "--approach-axis");
  expect_usage_error("plan salt_can --out out.json --friction abc", "--friction");
  expect_usage_error("plan salt_can --out out.json --d-back=-0.1", "--d-back");
  expect_usage_error("plan salt_can --out no_dir/out.json", "no_dir");
  expect_usage_error("plan salt_can --out out.json --hand missing_hand.urdf --quiet", "missing_hand.urdf");
  expect_usage_error("render missing.json --out out.png", "missing.json");
  std::ofstream(dir_ / "bad.json") << "{\"schema\": \"medial_grasp/result/1\"}";
  expect_usage_error("render bad.json --out out.png", "bad.json");
  expect_usage_error("render bad.json --view fig9 --out out.png", "--view");
  expect_usage_error("scan salt_can --views 0 --out map.bt", "--views");
  expect_usage_error("scan salt_can --out map.txt", "--out");
  expect_usage_error("table --objects nothing_here --out .", "nothing_here");
  expect_usage_error("plan salt_can --out out.json --views=-1", "--views");
  expect_usage_error("plan salt_can --out out.json --views 2 --scan-voxel 0", "--scan-voxel");
  expect_usage_error("table --objects salt_can --views 0 --out .", "--views");
  expect_usage_error("frobnicate", "frobnicate");
}

}  // namespace
