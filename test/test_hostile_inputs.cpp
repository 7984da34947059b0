// Hostile-input corpus (issue 9): every file of test/data/bad/MANIFEST, and a few multi-megabyte
// files generated here, is given to `medial_grasp plan`. A hostile file must make it exit 2 with a
// message on stderr that starts with "error:", names the file and the problem, within 2 s, with a
// peak RSS of at most 4 x file size + 64 MiB (ru_maxrss of the child from wait4, which includes
// the isolated parser processes it waited for), and without writing any output file. Valid-but-odd
// files either succeed (and then write the result) or fail in the same way with a specific message.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "child_process.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;

namespace {

/// One MANIFEST row: a corpus file, how to run it, and what stderr must contain.
struct Case {
  std::string file;                  ///< Path relative to the corpus folder, or absolute (generated).
  std::string mode;                  ///< "object", "hand" or "odd".
  std::vector<std::string> needles;  ///< Substrings stderr must contain on failure.
  std::vector<std::string> args;     ///< Extra arguments.
  std::string label;                 ///< Test name suffix.
};

/// Time limits are multiplied by this under sanitizers (their builds run several times slower).
double time_scale() {
  if (const char* s = std::getenv("MEDIAL_GRASP_TEST_TIME_SCALE")) return std::max(1.0, std::atof(s));
#ifdef MEDIAL_GRASP_SANITIZED
  return 10.0;
#else
  return 1.0;
#endif
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, sep)) {
    if (!part.empty()) out.push_back(part);
  }
  return out;
}

std::string label_of(const std::string& file, const std::vector<std::string>& args) {
  std::string s = file;
  for (const auto& a : args) s += "_" + a;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return s;
}

std::vector<Case> manifest() {
  std::vector<Case> cases;
  std::ifstream in(std::string(MEDIAL_GRASP_BAD_DIR) + "/MANIFEST");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string col;
    while (std::getline(ss, col, '\t')) cols.push_back(col);
    cols.resize(4);
    Case c{cols[0], cols[1], split(cols[2], '|'), split(cols[3], ' '), ""};
    c.label = label_of(c.file, c.args);
    cases.push_back(c);
  }
  return cases;
}

struct Run {
  int exit_code = -1;
  int signal = 0;
  double wall_s = 0.0;
  long max_rss_kib = 0;
  std::string out, err;
};

// Runs the CLI in `cwd` with stdout/stderr captured to files in `capture`; kills it after 120 s.
Run run_cli(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& capture) {
  const fs::path out = capture / "stdout.txt", err = capture / "stderr.txt";
  std::vector<std::string> argv_s{MEDIAL_GRASP_CLI};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // The superbuild runs the tool uninstalled: the hand models come from the source tree then.
    ::setenv("MEDIAL_GRASP_MODELS_DIR", MEDIAL_GRASP_MODELS_SOURCE_DIR, 0);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) ::_exit(126);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  Run r;
  int status = 0;
  rusage usage{};
  for (;;) {
    const pid_t w = ::wait4(pid, &status, WNOHANG, &usage);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(120)) {
      ::kill(pid, SIGKILL);
      ::wait4(pid, &status, 0, &usage);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  r.max_rss_kib = usage.ru_maxrss;
  r.out = test_support::read_text(out);
  r.err = test_support::read_text(err);
  return r;
}

// Runs one case and checks the contract; `bytes` is the size the memory bound is computed from.
void check_case(const Case& c, const fs::path& file, std::uintmax_t bytes) {
  const test_support::ScratchDir scratch("hostile_" + c.label);
  const fs::path& work = scratch.path();
  const fs::path out_dir = work / "out";
  fs::create_directories(out_dir);
  std::vector<std::string> args{"plan"};
  if (c.mode == "hand") {
    args.insert(args.end(), {"salt_can", "--hand", file.string()});
  } else {
    args.push_back(file.string());
  }
  args.insert(args.end(), {"--out", (out_dir / "out.json").string()});
  if (c.mode != "odd") args.push_back("--quiet");
  args.insert(args.end(), c.args.begin(), c.args.end());
  const Run r = run_cli(args, MEDIAL_GRASP_BAD_DIR, work);
  std::printf("%-48s exit %d  %.2f s  peak RSS %.1f MiB (bound %.1f MiB)  %s\n", c.label.c_str(), r.exit_code,
              r.wall_s, r.max_rss_kib / 1024.0, (4.0 * static_cast<double>(bytes) + (64 << 20)) / (1 << 20),
              r.err.substr(0, r.err.find('\n')).c_str());
  ASSERT_EQ(r.signal, 0) << "killed by signal " << r.signal << "\n" << r.err;
  if (c.mode == "odd" && r.exit_code == 0) {
    // Succeeded: the result was written and the warnings name what is odd.
    EXPECT_TRUE(fs::is_regular_file(out_dir / "out.json"));
    EXPECT_GT(fs::file_size(out_dir / "out.json"), 100u);
    for (const auto& n : c.needles) EXPECT_NE(r.err.find(n), std::string::npos) << "no '" << n << "' in\n" << r.err;
    return;
  }
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << "stderr does not start with 'error:':\n" << r.err;
  const std::string name = file.filename().string();
  EXPECT_NE(r.err.find(name), std::string::npos) << "message does not name " << name << ":\n" << r.err;
  for (const auto& n : c.needles) EXPECT_NE(r.err.find(n), std::string::npos) << "no '" << n << "' in\n" << r.err;
  // The loader's checks name the problem before CGAL parses: its generic refusal means a gap.
  EXPECT_EQ(r.err.find("reader rejected it"), std::string::npos) << "generic CGAL message:\n" << r.err;
  EXPECT_LE(r.wall_s, 2.0 * time_scale()) << r.err;
#ifndef MEDIAL_GRASP_SANITIZED
  // Sanitizer runtimes add their own shadow memory: the bound holds for the plain build.
  EXPECT_LE(static_cast<double>(r.max_rss_kib) * 1024.0, 4.0 * static_cast<double>(bytes) + (64 << 20));
#endif
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(out_dir)) left.push_back(e.path().filename().string());
  EXPECT_TRUE(left.empty()) << "wrote " << left.size() << " file(s), e.g. " << (left.empty() ? "" : left[0]);
  fs::remove_all(work);
}

class Corpus : public ::testing::TestWithParam<Case> {};

TEST_P(Corpus, RejectedCleanly) {
  const Case& c = GetParam();
  const fs::path file = fs::path(MEDIAL_GRASP_BAD_DIR) / c.file;
  std::error_code ec;
  // Links to devices and dangling links count as the size of the link itself (nothing to read).
  const std::uintmax_t bytes = fs::is_regular_file(file, ec) ? fs::file_size(file, ec) : 0;
  check_case(c, c.file, bytes);
}

INSTANTIATE_TEST_SUITE_P(Bad, Corpus, ::testing::ValuesIn(manifest()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.label; });

TEST(CorpusManifest, CoversEveryFileAndHasFifty) {
  const auto cases = manifest();
  std::set<std::string> listed;
  for (const auto& c : cases) listed.insert(c.file);
  std::size_t hostile = 0;
  for (const auto& c : cases) hostile += c.mode != "odd";
  EXPECT_GE(hostile, 50u);
  for (const auto& e : fs::directory_iterator(MEDIAL_GRASP_BAD_DIR)) {
    const std::string name = e.path().filename().string();
    if (name == "MANIFEST" || name == "make_corpus.py" || name == "README.md" || name == "support") continue;
    // A broken URDF's valid companion sits beside it under the same stem.
    const std::string suffix = ".hand.json";
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0 &&
        listed.count(name.substr(0, name.size() - suffix.size()) + ".urdf")) {
      continue;
    }
    EXPECT_TRUE(listed.count(name)) << name << " is in test/data/bad/ but not in its MANIFEST";
  }
}

// ---- Multi-megabyte files, generated here rather than committed -------------------------------

constexpr std::size_t kBig = std::size_t{8} << 20;

class Generated : public ::testing::Test {
 protected:
  // Writes `text` to a file, runs it, checks the contract.
  void expect_rejected(const std::string& name, const std::string& text, const std::string& mode,
                       const std::vector<std::string>& needles) {
    const fs::path file = dir_.path() / name;
    std::ofstream(file, std::ios::binary) << text;
    Case c{file.string(), mode, needles, {}, label_of(name, {})};
    check_case(c, file, text.size());
  }
  test_support::ScratchDir dir_{"hostile_generated"};
};

const char* kTetra = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\n";

TEST_F(Generated, MegabyteNumberInObj) {
  expect_rejected("big_number.obj", "v " + std::string(kBig, '1') + " 0 0\n" + kTetra + "f 1 2 3\n", "object",
                  {"line 1", "not a finite number"});
}

TEST_F(Generated, MegabyteCommentThenNan) {
  expect_rejected("big_comment.obj", "# " + std::string(kBig, 'x') + "\n" + kTetra + "v nan 0 0\nf 1 2 3\n", "object",
                  {"line 6", "'nan'"});
}

TEST_F(Generated, MegabytePolygon) {
  std::string face = "f";
  while (face.size() < kBig) face += " 1 2 3 4";
  expect_rejected("big_polygon.obj", std::string(kTetra) + face + "\n", "object", {"line 5", "corners"});
}

TEST_F(Generated, MegabyteLineInAsciiStl) {
  expect_rejected("big_line.stl",
                  "solid x\nfacet normal 0 0 0\nouter loop\nvertex " + std::string(kBig, '9') + " 0 0\n", "object",
                  {"line 4", "not a finite number"});
}

TEST_F(Generated, MegabytePlyHeader) {
  expect_rejected("big_header.ply", "ply\nformat ascii 1.0\ncomment " + std::string(kBig, 'c') + "\nend_header\n",
                  "object", {"no end_header"});
}

TEST_F(Generated, MegabyteBinaryStlWithNanAtTheEnd) {
  const std::uint32_t n = kBig / 50;
  std::string stl(80, ' ');
  stl.append(reinterpret_cast<const char*>(&n), 4);
  const float tri[12] = {0, 0, 1, 0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0};
  for (std::uint32_t i = 0; i < n; ++i) {
    stl.append(reinterpret_cast<const char*>(tri), sizeof tri);
    stl.append(2, '\0');
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&stl[stl.size() - 2 - 4], &nan, 4);
  expect_rejected("big_nan.stl", stl, "object", {"triangle " + std::to_string(n - 1), "non-finite"});
}

TEST_F(Generated, DeeplyNestedUrdf) {
  // TinyXML parses recursively: 200 000 nested elements overflow its stack unless refused first.
  std::string xml = "<robot name=\"deep\">";
  for (int i = 0; i < 200000; ++i) xml += "<a>";
  for (int i = 0; i < 200000; ++i) xml += "</a>";
  xml += "</robot>\n";
  std::ifstream companion(std::string(MEDIAL_GRASP_BAD_DIR) + "/support/gripper.hand.json");
  std::stringstream text;
  text << companion.rdbuf();
  std::string json = text.str();
  const std::string from = "\"gripper.urdf\"";
  json.replace(json.find(from), from.size(), "\"deep.urdf\"");
  std::ofstream(dir_.path() / "deep.hand.json") << json;
  expect_rejected("deep.urdf", xml, "hand", {"nested deeper than"});
}

TEST_F(Generated, DeeplyNestedCompanion) {
  expect_rejected("deep_json.hand.json",
                  "{\"schema\": " + std::string(1000000, '[') + std::string(1000000, ']') + "}", "hand",
                  {"nested deeper than"});
}

}  // namespace
