#include "medial_grasp/perception/object_loader.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "medial_grasp/perception/mesh_query.hpp"
#include "medial_grasp/perception/surface_sampler.hpp"
#include "soup_reader.hpp"

namespace medial_grasp {
namespace {

namespace fs = std::filesystem;

class ObjectLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mg_loader_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& bytes) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  // Loads and expects failure whose message names the file and contains `what`.
  void expect_error(const std::string& path, const std::string& what, const LoadOptions& opt = {}) {
    LoadedObject obj;
    const Status s = load_object(path, opt, &obj);
    EXPECT_FALSE(s.ok()) << path;
    EXPECT_NE(s.code(), StatusCode::kOk);
    EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(what), std::string::npos) << "expected '" << what << "' in: " << s.message();
  }

  fs::path dir_;
};

// Unit cube with faces wound inward (as real scans often are), as OBJ / OFF text.
const char* kCubeVertices = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n";
const int kCubeInward[12][3] = {{0, 1, 2}, {1, 3, 2}, {4, 6, 5}, {5, 6, 7}, {0, 4, 1}, {1, 4, 5},
                                {2, 3, 6}, {3, 7, 6}, {0, 2, 4}, {2, 6, 4}, {1, 5, 3}, {3, 5, 7}};

std::string cube_obj() {
  std::string s = "# inward cube\nmtllib missing.mtl\n";
  std::string v = kCubeVertices;
  std::size_t pos = 0;
  while ((pos = v.find('\n')) != std::string::npos) {
    s += "v " + v.substr(0, pos) + "\n";
    v.erase(0, pos + 1);
  }
  for (const auto& f : kCubeInward) {
    s += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
  }
  return s;
}

std::string cube_off() {
  std::string s = "OFF\n8 12 0\n";
  s += kCubeVertices;
  for (const auto& f : kCubeInward) {
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  }
  return s;
}

Eigen::Vector3d cube_vertex(int i) { return Eigen::Vector3d(i & 1, (i >> 1) & 1, (i >> 2) & 1); }

std::string cube_stl_ascii() {
  std::string s = "solid cube\n";
  for (const auto& f : kCubeInward) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = cube_vertex(f[k]);
      s += "   vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
    }
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid cube\n";
}

std::string stl_binary(const std::vector<std::array<Eigen::Vector3f, 3>>& tris, std::uint32_t claimed) {
  std::string s(80, ' ');
  s.append(reinterpret_cast<const char*>(&claimed), 4);
  for (const auto& t : tris) {
    const float n[3] = {0, 0, 0};
    s.append(reinterpret_cast<const char*>(n), 12);
    for (const auto& p : t) s.append(reinterpret_cast<const char*>(p.data()), 12);
    s.append(2, '\0');
  }
  return s;
}

std::vector<std::array<Eigen::Vector3f, 3>> cube_triangles() {
  std::vector<std::array<Eigen::Vector3f, 3>> t;
  for (const auto& f : kCubeInward) {
    t.push_back({cube_vertex(f[0]).cast<float>(), cube_vertex(f[1]).cast<float>(), cube_vertex(f[2]).cast<float>()});
  }
  return t;
}

std::string cube_ply(bool binary) {
  std::string s = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                  " 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  if (!binary) {
    s += kCubeVertices;
    for (const auto& f : kCubeInward) {
      s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
    }
    return s;
  }
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f p = cube_vertex(i).cast<float>();
    s.append(reinterpret_cast<const char*>(p.data()), 12);
  }
  for (const auto& f : kCubeInward) {
    s.push_back('\3');
    for (int k = 0; k < 3; ++k) {
      const std::int32_t v = f[k];
      s.append(reinterpret_cast<const char*>(&v), 4);
    }
  }
  return s;
}

void expect_unit_cube(const LoadedObject& obj) {
  EXPECT_EQ(obj.mesh.faces.size(), 12u);
  EXPECT_EQ(obj.mesh.vertices.size(), 8u);
  EXPECT_TRUE(obj.report.closed);
  EXPECT_EQ(obj.report.components, 1u);
  EXPECT_NEAR(obj.report.signed_volume, 1.0, 1e-6);
  EXPECT_EQ(obj.report.flipped_faces, 12u);
  EXPECT_NEAR(obj.report.bbox_min.z(), 0.0, 1e-9);
  EXPECT_NEAR(obj.report.bbox_min.x(), -0.5, 1e-6);
}

TEST_F(ObjectLoader, EveryFormatLoadsTheInwardCubeOutward) {
  const std::vector<std::pair<std::string, std::string>> files{
      {"cube.obj", cube_obj()},           {"cube.off", cube_off()},
      {"cube_ascii.stl", cube_stl_ascii()}, {"cube_binary.stl", stl_binary(cube_triangles(), 12)},
      {"cube_ascii.ply", cube_ply(false)}, {"cube_binary.ply", cube_ply(true)},
      {"CUBE_UPPER.OBJ", cube_obj()}};
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    LoadedObject obj;
    LoadOptions placed;
    placed.place_on_support_plane = true;
    const Status s = load_object(write(name, bytes), placed, &obj);
    ASSERT_TRUE(s.ok()) << s.to_string();
    expect_unit_cube(obj);
    EXPECT_FALSE(obj.builtin);
  }
}

TEST_F(ObjectLoader, UnitsUpAxisAndPlacement) {
  // A 1 x 2 x 3 box modelled in millimetres with y up.
  std::string s = "OFF\n8 12 0\n";
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p = cube_vertex(i).cwiseProduct(Eigen::Vector3d(1, 3, 2)) * 100.0 + Eigen::Vector3d(500, 70, 9);
    s += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  }
  for (const auto& f : kCubeInward) {
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  }
  const std::string path = write("box_mm.off", s);
  LoadOptions opt;
  ASSERT_TRUE(parse_units("mm", &opt.scale).ok());
  ASSERT_TRUE(parse_up_axis("y", &opt.up).ok());
  LoadedObject kept;
  ASSERT_TRUE(load_object(path, opt, &kept).ok());
  // The default keeps the file's coordinates: the box stays 0.5 m off centre in x.
  EXPECT_GT(kept.report.bbox_min.x() + kept.report.bbox_max.x(), 0.5);
  opt.place_on_support_plane = true;
  LoadedObject obj;
  ASSERT_TRUE(load_object(path, opt, &obj).ok());
  const Eigen::Vector3d ext = obj.report.bbox_max - obj.report.bbox_min;
  EXPECT_NEAR(ext.z(), 0.3, 1e-9);  // file y (300 mm) is up
  EXPECT_NEAR(ext.x(), 0.1, 1e-9);
  EXPECT_NEAR(ext.y(), 0.2, 1e-9);
  EXPECT_NEAR(obj.report.bbox_min.z(), 0.0, 1e-12);
  EXPECT_NEAR(obj.report.bbox_min.x() + obj.report.bbox_max.x(), 0.0, 1e-12);
  EXPECT_NEAR(obj.report.signed_volume, 0.006, 1e-9);
  // Millimetre coordinates read as metres exceed a 1 m sane extent.
  LoadOptions metres;
  metres.max_extent = 1.0;
  expect_error(path, "sane extent", metres);
  double scale = 0.0;
  EXPECT_FALSE(parse_units("-3", &scale).ok());
  EXPECT_FALSE(parse_units("furlong", &scale).ok());
  EXPECT_TRUE(parse_units("0.0254", &scale).ok());
  EXPECT_DOUBLE_EQ(scale, 0.0254);
  UpAxis up;
  EXPECT_TRUE(parse_up_axis("-Z", &up).ok());
  EXPECT_EQ(up, UpAxis::kMinusZ);
  EXPECT_FALSE(parse_up_axis("w", &up).ok());
}

TEST_F(ObjectLoader, MissingDirectoryEmptyExtension) {
  LoadedObject obj;
  const std::string missing = (dir_ / "nope.obj").string();
  const Status s = load_object(missing, &obj);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(s.message().find("no such file"), std::string::npos);
  fs::create_directories(dir_ / "folder.obj");
  expect_error((dir_ / "folder.obj").string(), "is a directory");
  expect_error(write("empty.stl", ""), "empty file");
  expect_error(write("cube.txt", cube_obj()), "unknown mesh extension");
  expect_error(write("noext", cube_obj()), "unknown mesh extension");
}

TEST_F(ObjectLoader, GarbageAndLyingHeaders) {
  expect_error(write("garbage.off", "this is not a mesh at all\n\x01\x02"), "not an OFF file");
  expect_error(write("garbage.ply", "plx\n"), "not a PLY file");
  expect_error(write("garbage.obj", "hello\nv 1 2\nf a b c\n"), "garbage.obj");
  // A PLY header claiming 10^9 vertices in a tiny file is refused before parsing.
  expect_error(write("huge.ply", "ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\n"
                                 "property float y\nproperty float z\nelement face 0\nend_header\n0 0 0\n"),
               "more than the limit");
  expect_error(write("lying.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000\n"
                                  "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                                  "property list uchar int vertex_indices\nend_header\n0000"),
               "truncated or lying counts");
  expect_error(write("lying.off", "OFF\n3000000 1 0\n0 0 0\n"), "truncated or lying counts");
  expect_error(write("badcount.off", "OFF\n-5 x 0\n"), "malformed count");
  expect_error(write("lying.stl", stl_binary(cube_triangles(), 1000000)), "truncated or lying count");
  auto truncated = stl_binary(cube_triangles(), 12);
  truncated.resize(84 + 50 * 5 + 17);
  expect_error(write("truncated.stl", truncated), "truncated");
  expect_error(write("short.stl", std::string(40, 'x')), "shorter than the 84-byte header");
}

TEST_F(ObjectLoader, PlyHeadersWithUnknownLinesOrEmptyHugeElementsAreRefused) {
  // Found by fuzz_mesh_loader (2026-12-22): "element vurtex 4000000000" whose property lines were
  // garbled, so it had none: the entry-by-entry walk and CGAL's reader spent seconds of CPU under
  // ASan on a 0.8 kB file (test/fuzz/corpus/fuzz_mesh_loader/).
  const std::string tail = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  expect_error(write("empty_huge.ply", "ply\nformat ascii 1.0\nelement vurtex 4000000000\n" + tail),
               "PLY element 'vurtex' has 4000000000 entries, more than the limit");
  expect_error(write("empty.ply", "ply\nformat ascii 1.0\nelement extra 7\n" + tail),
               "PLY element 'extra' has 7 entries but no properties");
  expect_error(write("keyword.ply", "ply\nformat ascii 1.0\noprperty float x\n" + tail),
               "PLY header line 3 starts with 'oprperty'");
  // Comments and obj_info lines stay allowed.
  LoadedObject obj;
  const std::string ok = write("commented.ply", "ply\nformat ascii 1.0\ncomment made by hand\nobj_info x\n" + tail);
  const Status s = load_object(ok, &obj);
  EXPECT_TRUE(s.ok()) << s.to_string();
}

TEST_F(ObjectLoader, NonFiniteCoordinatesAndBadIndices) {
  auto tris = cube_triangles();
  tris[3][1] = Eigen::Vector3f(std::numeric_limits<float>::quiet_NaN(), 0, 0);
  expect_error(write("nan.stl", stl_binary(tris, 12)), "non-finite coordinate");
  tris = cube_triangles();
  tris[5][2] = Eigen::Vector3f(0, std::numeric_limits<float>::infinity(), 0);
  expect_error(write("inf.stl", stl_binary(tris, 12)), "non-finite coordinate");
  expect_error(write("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"), "index");
  expect_error(write("flat.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n"), "no triangle with non-zero area");
}

TEST_F(ObjectLoader, RepairsAndWarnings) {
  // Duplicate vertices (welded), a zero-area face, a duplicate face, an unused vertex, one face
  // wound against its neighbours.
  std::string s = "OFF\n10 14 0\n";
  s += kCubeVertices;
  s += "1 1 1\n5 5 5\n";  // vertex 8 duplicates 7, vertex 9 unused
  std::vector<std::array<int, 3>> faces;
  for (const auto& f : kCubeInward) faces.push_back({f[0], f[1], f[2]});
  for (auto& f : faces) std::swap(f[1], f[2]);  // outward
  std::swap(faces[4][1], faces[4][2]);        // one inconsistent face
  faces[11] = {3, 8, 5};                       // uses the duplicate of vertex 7
  faces.push_back({0, 1, 1});                  // degenerate
  faces.push_back(faces[0]);                   // duplicate
  for (const auto& f : faces) {
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  }
  LoadedObject obj;
  const Status st = load_object(write("repair.off", s), &obj);
  ASSERT_TRUE(st.ok()) << st.to_string();
  EXPECT_EQ(obj.report.welded_vertices, 1u);
  EXPECT_EQ(obj.report.removed_unused_vertices, 1u);
  EXPECT_EQ(obj.report.dropped_zero_area_faces, 1u);
  EXPECT_EQ(obj.report.dropped_duplicate_faces, 1u);
  EXPECT_EQ(obj.report.flipped_faces, 1u);
  EXPECT_TRUE(obj.report.closed);
  EXPECT_NEAR(obj.report.signed_volume, 1.0, 1e-9);
  EXPECT_NE(obj.report.to_string().find("closed"), std::string::npos);
}

TEST_F(ObjectLoader, OpenMeshesAndSeveralShellsAreKept) {
  std::string s = "OFF\n16 22 0\n";
  s += kCubeVertices;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p = cube_vertex(i) + Eigen::Vector3d(3, 0, 0);
    s += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  }
  for (int c = 0; c < 2; ++c) {
    for (int f = 0; f < (c == 0 ? 12 : 10); ++f) {  // the second cube lacks its x = 1 face
      s += "3 " + std::to_string(kCubeInward[f][0] + 8 * c) + " " + std::to_string(kCubeInward[f][1] + 8 * c) +
           " " + std::to_string(kCubeInward[f][2] + 8 * c) + "\n";
    }
  }
  LoadedObject obj;
  ASSERT_TRUE(load_object(write("shells.off", s), &obj).ok());
  EXPECT_EQ(obj.report.components, 2u);
  EXPECT_FALSE(obj.report.closed);
  EXPECT_EQ(obj.report.boundary_edges, 4u);
  EXPECT_EQ(obj.mesh.faces.size(), 22u);
  ASSERT_GE(obj.report.warnings.size(), 2u);
  EXPECT_NE(obj.report.to_string().find("open mesh"), std::string::npos);
  EXPECT_NE(obj.report.to_string().find("2 separate shells"), std::string::npos);
}

TEST_F(ObjectLoader, BuiltinNamesAreAcceptedAsPaths) {
  LoadedObject obj;
  ASSERT_TRUE(load_object("salt_can", &obj).ok());
  EXPECT_TRUE(obj.builtin);
  EXPECT_EQ(obj.report.format, "builtin");
  EXPECT_TRUE(obj.report.closed);
  EXPECT_EQ(obj.report.flipped_faces, 0u);
  EXPECT_EQ(obj.paper.name, "salt_can");
  EXPECT_GT(obj.report.signed_volume, 5e-4);
  const Status s = load_object("salt_cann", &obj);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(s.message().find("built-in"), std::string::npos);
}

// A crash, a CPU hog and an allocation storm inside the parser helper become statuses.
Status unused_reader(int, void*) { return Status(StatusCode::kInternal, "no result"); }

Status run_selftest(const std::string& what, const std::string& mode, std::size_t memory, unsigned cpu) {
  return detail::run_isolated(what, memory, cpu, detail::ParserRequest{mode, {}, nullptr}, &unused_reader, nullptr);
}

TEST(Isolation, ParserCrashBecomesInvalidInput) {
  const Status s = run_selftest("crash.obj", "selftest-crash", std::size_t{1} << 30, 5);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  // SIGSEGV, or SIGABRT from a sanitizer's handler that reports it first.
  EXPECT_NE(s.message().find("crash.obj: the file parser crashed (signal "), std::string::npos) << s.message();
}

TEST(Isolation, ParserCpuHogBecomesInvalidInput) {
  // Invalid input, not a timeout: callers read kTimeout as a planner time budget that ran out.
  const Status s = run_selftest("spin.obj", "selftest-spin", std::size_t{1} << 30, 1);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("spin.obj: the parser exceeded its CPU limit of 1 s"), std::string::npos) << s.message();
}

TEST(Isolation, ParserAllocationStormBecomesOutOfMemory) {
  // Under ASan / TSan there is no address-space limit (see address_space_limit_enforced()).
  if (!detail::address_space_limit_enforced()) GTEST_SKIP() << "no RLIMIT_AS under this sanitizer";
  const Status s = run_selftest("hog.obj", "selftest-hog", std::size_t{256} << 20, 10);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("hog.obj: the parser ran out of memory"), std::string::npos) << s.message();
}

TEST(Isolation, UnknownModeIsAnInternalError) {
  const Status s = run_selftest("odd.obj", "no-such-mode", std::size_t{1} << 30, 1);
  EXPECT_EQ(s.code(), StatusCode::kInternal);
  EXPECT_NE(s.message().find("refused its command line (mode 'no-such-mode')"), std::string::npos) << s.message();
}

TEST(Isolation, MissingHelperIsAnInternalErrorNamingIt) {
  ::setenv("MEDIAL_GRASP_PARSER", "/nonexistent/medial_grasp_parser", 1);
  const Status s = run_selftest("any.obj", "selftest-crash", std::size_t{1} << 30, 1);
  ::unsetenv("MEDIAL_GRASP_PARSER");
  EXPECT_EQ(s.code(), StatusCode::kInternal);
  EXPECT_NE(s.message().find("any.obj: cannot start the parser helper /nonexistent/medial_grasp_parser"),
            std::string::npos)
      << s.message();
}

// The helper runs in a process started from a multithreaded one with threads busy allocating:
// the situation in which a forked child could inherit a held allocator lock.
TEST_F(ObjectLoader, LoadsWhileOtherThreadsAllocate) {
  const std::string path = write("cube.obj", cube_obj());
  std::atomic<bool> stop{false};
  std::vector<std::thread> busy;
  for (int t = 0; t < 4; ++t) {
    busy.emplace_back([&stop] {
      while (!stop.load()) {
        std::vector<std::unique_ptr<int[]>> blocks;
        for (int i = 0; i < 64; ++i) blocks.emplace_back(new int[16 + i]);
      }
    });
  }
  int loaded = 0;
  for (int i = 0; i < 20; ++i) {
    LoadedObject obj;
    if (load_object(path, &obj).ok()) ++loaded;
  }
  stop = true;
  for (auto& t : busy) t.join();
  EXPECT_EQ(loaded, 20);
}

TEST(YcbScans, LoadRepairAndSample) {
  const std::string dir = std::string(MEDIAL_GRASP_TEST_DATA_DIR) + "/ycb/";
  for (const char* name : {"ycb_003_cracker_box.obj", "ycb_005_tomato_soup_can.obj", "ycb_024_bowl.obj",
                           "ycb_025_mug.obj"}) {
    SCOPED_TRACE(name);
    LoadedObject obj;
    LoadOptions placed;
    placed.place_on_support_plane = true;
    const Status s = load_object(dir + name, placed, &obj);
    ASSERT_TRUE(s.ok()) << s.to_string();
    std::printf("%s", obj.report.to_string().c_str());
    EXPECT_GT(obj.report.signed_volume, 0.0);
    EXPECT_NEAR(obj.report.bbox_min.z(), 0.0, 1e-12);
    EXPECT_NEAR(obj.report.bbox_min.x() + obj.report.bbox_max.x(), 0.0, 1e-12);
    EXPECT_GT(obj.mesh.faces.size(), 15000u);
    const SurfaceSamples samples = sample_surface(obj.mesh);
    EXPECT_GT(samples.size(), 200u);
    // Normals point outward: just outside along the normal is outside the solid, just inside is
    // inside (ray-parity vote on the open scans), for nearly all samples.
    const MeshQuery q(obj.mesh);
    int good = 0, checked = 0;
    for (std::size_t i = 0; i < samples.size(); i += 7, ++checked) {
      const double eps = 5e-4;
      if (!q.is_inside(samples.points[i] + eps * samples.normals[i]) &&
          q.is_inside(samples.points[i] - eps * samples.normals[i])) {
        ++good;
      }
    }
    EXPECT_GT(good, 0.9 * checked);
  }
}

}  // namespace
}  // namespace medial_grasp
