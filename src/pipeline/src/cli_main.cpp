// The `medial_grasp` command-line tool: plan, table, scan, render, bench (issue 7).
// Exit status: 0 success, 1 planning/internal failure, 2 bad input or options ("error: ...").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numeric>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "medial_grasp/perception/object_loader.hpp"
#include "medial_grasp/perception/occupancy_map.hpp"
#include "medial_grasp/perception/paper_objects.hpp"
#include "medial_grasp/pipeline/atomic_file.hpp"
#include "medial_grasp/pipeline/pipeline.hpp"
#include "medial_grasp/pipeline/render.hpp"
#include "medial_grasp/pipeline/result_json.hpp"
#include "medial_grasp/pipeline/table.hpp"
#include "viewer_command.hpp"
#include "cli_serve.hpp"

namespace mg = medial_grasp;

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

mg::CancellationToken g_cancel;

extern "C" void on_interrupt(int) { g_cancel.cancel(); }

// Warnings (loader findings, partial results) go to stderr through spdlog; --quiet silences them.
std::shared_ptr<spdlog::logger> logger(bool quiet) {
  static std::shared_ptr<spdlog::logger> log = [] {
    auto l = spdlog::stderr_color_mt("medial_grasp");
    l->set_pattern("%^%l%$: %v");
    return l;
  }();
  log->set_level(quiet ? spdlog::level::err : spdlog::level::info);
  return log;
}

int fail_usage(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  return kExitUsage;
}

// Maps a status to the tool's exit convention.
int report(const mg::Status& status, const std::string& context) {
  if (status.ok()) return 0;
  std::fprintf(stderr, "error: %s%s\n", context.empty() ? "" : (context + ": ").c_str(), status.message().c_str());
  const bool usage = status.code() == mg::StatusCode::kInvalidInput || status.code() == mg::StatusCode::kIoError ||
                     status.code() == mg::StatusCode::kDegenerate;
  return usage ? kExitUsage : kExitFailure;
}

// ---- Options shared by plan, table and bench ---------------------------------------------------

struct PlanCli {
  mg::PlanOptions options;
  std::string planner = "medial";
  std::string units = "m";
  std::vector<double> d_back;
  bool no_jitter = false;
  bool no_thumb_rest = false;
  bool both_thumb_sides = false;
  bool star_symmetry_per_plane = false;
  bool no_end_face_limit = false;
  bool no_long_axis = false;
  bool no_flat_top = false;
  bool no_pinch = false;
  double resolution = 0.0, d_thresh = 0.0, d_cut = 0.0, slice_spacing = 0.0, baseline_spacing = 0.0;
  double min_object_angle_deg = medial_grasp::kSlicePlannerMinObjectAngle * 180.0 / M_PI;
  std::string approach_axis = "palm_normal";
};

void add_paper_options(CLI::App* app, PlanCli* c, bool with_object_settings) {
  mg::PlanOptions& o = c->options;
  if (with_object_settings) {
    app->add_option("--resolution", c->resolution,
                    "Surface sampling resolution rho [m] (paper: 0.01; default: the built-in object's setting, "
                    "0.02 for salad_bowl, else 0.01)");
    app->add_option("--units", c->units, "File units: m, cm, mm or metres per unit")->capture_default_str();
    app->add_option("--up", o.up, "Support plane normal in the file: x|y|z|-x|-y|-z")->capture_default_str();
    app->add_option("--views", o.depth_views,
                    "Plan on a simulated depth scan from this many views (unseen cells solid) and evaluate "
                    "the grasps on the model (0: plan on the model)")
        ->capture_default_str();
  }
  app->add_option("--scan-voxel", o.depth_voxel, "OcTree leaf size of the --views scans [m]")->capture_default_str();
  app->add_option("--map-smoothing", o.map_smoothing,
                  "Taubin smoothing passes over the voxel boundary of an OctoMap or --views scan (0: sample the "
                  "voxel staircase)")
      ->capture_default_str();
  app->add_option("--hand", o.hand_urdf, "Hand URDF with companion file (default: ARMAR-III right hand)");
  app->add_flag("--left", o.left_hand, "Use the left hand (mirror image)");
  app->add_option("--friction", o.friction, "Coulomb friction coefficient mu (paper: 0.5)")->capture_default_str();
  app->add_option("--cone-edges", o.cone_edges, "Edges of the linearised friction cone")->capture_default_str();
  app->add_flag("--table", o.support_obstacle,
                "Evaluate on a table: the support plane is a solid obstacle for the hand (approach and closing stop on "
                "it; a hand starting below it is not executed). Off: the paper's scene, the object alone");
  app->add_option("--table-lift", o.support_lift,
                  "With --table: raise a level or downward approach whose hand would start below the table until "
                  "the hand clears it by this much [m], if the target stays within the object's height (0: never; "
                  "raised grasps mostly duplicate higher ones)")
      ->capture_default_str();
  app->add_option("--approach-axis", c->approach_axis,
                  "Hand axis moved along the approach direction: palm_normal (Berenson et al.) or gcp "
                  "(the hand model's grasp centre point frame: axis and point)")
      ->capture_default_str();
  app->add_option("--k1", o.k1, "Slice rule constant k1: hull points of a circle (paper: 40)")->capture_default_str();
  app->add_option("--k2", o.k2, "Slice rule constant k2 (paper: 10)")->capture_default_str();
  app->add_option("--k3", o.k3, "Slice rule constant k3: hull area [m^2] (paper: 0.0001)")->capture_default_str();
  app->add_option("--d-thresh", c->d_thresh, "d_thresh [m] (paper: 5 rho)");
  app->add_option("--d-cut", c->d_cut, "MST edge cut length d_cut [m] (paper: 5 rho)");
  app->add_option("--slice-spacing", c->slice_spacing, "Distance between slice planes [m] (paper: rho)");
  app->add_option("--min-object-angle", c->min_object_angle_deg,
                  "Object-angle floor of the medial balls the slices analyse [deg] (0: every ball, as the "
                  "paper's Tight Cocone output; the grid planner applies its own 120)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 180.0));
  app->add_option("--thumb-clearance", o.thumb_clearance,
                  "Medial planner, palm normal: gap between the thumb's pad and an object narrower than the "
                  "hand's thumb-side room, which is rested against the thumb [m]")
      ->capture_default_str();
  app->add_flag("--no-thumb-rest", c->no_thumb_rest,
                "Medial planner: keep every target on its structure (the palm centre's line through it), "
                "however narrow the object");
  app->add_flag("--no-pinch", c->no_pinch,
                "Medial planner: place sections shallower than the hand's pinch_width (companion file, per approach "
                "axis) as wider ones, instead of towards the fingertips");
  app->add_flag("--both-thumb-sides", c->both_thumb_sides,
                "Medial planner, palm normal: keep both rolls of each approach even where one puts the "
                "straight thumb onto the object and its flip does not");
  app->add_flag("--star-symmetry-per-plane", c->star_symmetry_per_plane,
                "Medial planner: judge a three-spike star's symmetry (paper section II-D.2) on each plane's "
                "spikes alone, not on their means over the adjacent planes");
  app->add_flag("--no-end-face-limit", c->no_end_face_limit,
                "Medial planner: compare the top and bottom grasps along the axis with the hand's largest ball, "
                "not with the largest end face it closes on in their preshape (the companion file's "
                "largest_end_face_diameter)");
  app->add_flag("--no-long-axis", c->no_long_axis,
                "Medial planner: slice parallel to the support plane only, also for an elongated object lying on it "
                "(by default such an object is sliced along its long axis as well)");
  app->add_flag("--no-flat-top", c->no_flat_top,
                "Medial planner: no top grasps on a flat object's medial sheet (by default an object lying flat, a "
                "remote or a soap bar, is also grasped from above across and along it)");
  app->add_option("--d-back", c->d_back,
                  "Back-off distances after first contact [m] (paper: 0 0.025; pitcher handle 0.07 0.08)")
      ->delimiter(',');
  app->add_option("--rolls", o.rolls, "Roll angles 0.125 pi k of the baseline (paper eq. 1: 8)")->capture_default_str();
  app->add_option("--baseline-spacing", c->baseline_spacing,
                  "Ray spacing of the surface-normal baseline [m] (paper: 0.01; salad_bowl 0.02)");
  app->add_flag("--no-jitter", c->no_jitter, "Exactly regular sampling grid (no sub-cell jitter)");
  app->add_option("--opening", o.opening, "Inner-cylinder rays for open objects: auto|on|off")->capture_default_str();
  app->add_option("--jobs,-j", o.jobs, "Evaluation threads (0: every core)")->capture_default_str();
  app->add_option("--seed", o.seed, "Seed of every random generator")->capture_default_str();
  app->add_option("--time-budget", o.time_budget_s,
                  "Wall-time budget per plan [s]; partial result with status timeout (0: none)")
      ->capture_default_str();
  app->add_option("--robust-samples", o.robust_samples, "Noisy trials of the robust quality (Dex-Net: 20)")
      ->capture_default_str();
}

// Applies the parsed strings and "unset" sentinels; returns an error naming the option.
std::string finish_plan_cli(PlanCli* c) {
  mg::PlanOptions& o = c->options;
  if (!mg::parse_planner_kind(c->planner, &o.planner)) {
    return "--planner: unknown planner '" + c->planner + "' (medial, grid, surface-normal)";
  }
  if (!mg::parse_approach_convention(c->approach_axis, &o.approach_axis)) {
    return "--approach-axis: unknown axis '" + c->approach_axis + "' (palm_normal, gcp)";
  }
  mg::Status s = mg::parse_units(c->units, &o.unit_scale);
  if (!s.ok()) return "--units: " + s.message();
  mg::UpAxis up;
  s = mg::parse_up_axis(o.up, &up);
  if (!s.ok()) return "--up: " + s.message();
  auto opt = [](double v) { return v == 0.0 ? std::optional<double>() : std::optional<double>(v); };
  o.resolution = opt(c->resolution);
  o.d_thresh = opt(c->d_thresh);
  o.d_cut = opt(c->d_cut);
  o.slice_spacing = opt(c->slice_spacing);
  o.min_object_angle = c->min_object_angle_deg * M_PI / 180.0;
  o.baseline_spacing = opt(c->baseline_spacing);
  o.d_back = c->d_back;
  o.jitter = !c->no_jitter;
  o.rest_against_thumb = !c->no_thumb_rest;
  o.choose_thumb_side = !c->both_thumb_sides;
  o.star_symmetry_over_adjacent_planes = !c->star_symmetry_per_plane;
  o.end_face_limit = !c->no_end_face_limit;
  o.long_axis_slicing = !c->no_long_axis;
  o.flat_top_grasps = !c->no_flat_top;
  o.pinch_thin_objects = !c->no_pinch;
  // Zero means "default" above; negative values are passed on so that validation names them.
  if (c->resolution < 0.0) o.resolution = c->resolution;
  if (c->d_thresh < 0.0) o.d_thresh = c->d_thresh;
  if (c->d_cut < 0.0) o.d_cut = c->d_cut;
  if (c->slice_spacing < 0.0) o.slice_spacing = c->slice_spacing;
  if (c->baseline_spacing < 0.0) o.baseline_spacing = c->baseline_spacing;
  // table and bench set the object per row: validate the rest with a stand-in.
  mg::PlanOptions check = o;
  if (check.object.empty()) check.object = "salt_can";
  const mg::Status v = mg::validate_plan_options(check);
  if (!v.ok()) return v.message();
  return "";
}

std::string parent_dir_error(const std::string& path, const std::string& option) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    return option + ": directory '" + parent.string() + "' of '" + path + "' does not exist";
  }
  return "";
}

std::string object_error(const std::string& object) {
  namespace fs = std::filesystem;
  if (mg::is_paper_object(object)) return "";
  std::error_code ec;
  if (!fs::exists(object, ec)) {
    std::string names;
    for (const auto& n : mg::paper_object_names()) names += (names.empty() ? "" : ", ") + n;
    return "OBJECT '" + object + "': no such file and not a built-in object (" + names + ")";
  }
  if (fs::is_directory(object, ec)) return "OBJECT '" + object + "': is a directory";
  return "";
}

// ---- plan --------------------------------------------------------------------------------------

struct PlanCommand {
  PlanCli cli;
  std::string out, image;
  bool quiet = false;
  bool geometry = false;

  void setup(CLI::App* app) {
    app->add_option("OBJECT", cli.options.object,
                    "Mesh (OBJ, STL, PLY, OFF), OctoMap (.bt, .ot) or built-in name (bread_box, prismatic_box, "
                    "salt_can, detergent, spray, cup, pitcher, salad_bowl)")
        ->required();
    app->add_option("--planner", cli.planner, "Candidate generator: medial|grid|surface-normal")->capture_default_str();
    add_paper_options(app, &cli, true);
    app->add_option("--top", cli.options.top, "Rank the K best grasps by robust quality (0: none)")->capture_default_str();
    app->add_option("--out,-o", out, "Result file (JSON, schema medial_grasp/result/1)");
    app->add_option("--image", image, "Also draw the Fig. 7 view (PNG)");
    app->add_flag("--geometry,--embed-geometry", geometry,
                  "Store mesh, samples, medial axis, slices and hand geometry in the result (for fig1/fig2 and view)");
    app->add_flag("--quiet,-q", quiet, "No progress on stderr");
  }

  int run() {
    std::string err = finish_plan_cli(&cli);
    if (err.empty()) err = object_error(cli.options.object);
    if (err.empty() && !out.empty()) err = parent_dir_error(out, "--out");
    if (err.empty() && !image.empty()) err = parent_dir_error(image, "--image");
    if (!err.empty()) return fail_usage(err);
    cli.options.record_geometry = geometry || !image.empty();
    mg::ProgressPrinter printer(quiet);
    mg::PlanResult result;
    const mg::Status status = mg::plan(cli.options, &result, printer.callback(), &g_cancel);
    printer.finish();
    const bool partial = status.code() == mg::StatusCode::kTimeout || status.code() == mg::StatusCode::kCancelled;
    if (!status.ok() && !partial) return report(status, "");
    for (const std::string& w : result.object.warnings) logger(quiet)->warn("{}: {}", cli.options.object, w);
    if (!out.empty()) {
      const int rc = report(mg::write_result_file(out, result, geometry), "");
      if (rc != 0) return rc;
    }
    if (!image.empty()) {
      const int rc = report(mg::render_figure(result, mg::FigureView::kFig7, image), "");
      if (rc != 0) return rc;
    }
    std::printf("%s%s%s\n", mg::summary_line(result).c_str(), partial ? " -- " : "", partial ? status.message().c_str() : "");
    if (partial) {
      // The (partial) result was written: a warning, and exit 1 so scripts notice.
      logger(false)->warn("{}", status.message());
      return kExitFailure;
    }
    return 0;
  }
};

// ---- table -------------------------------------------------------------------------------------

struct TableCommand {
  PlanCli cli;
  std::vector<std::string> objects;
  std::vector<std::string> planners{"medial", "surface-normal", "grid"};
  std::string out_dir = ".";
  std::vector<int> views;
  bool quiet = false;

  void setup(CLI::App* app) {
    app->add_option("--objects", objects, "Objects: built-in names or mesh files (default: the eight paper objects)");
    app->add_option("--planners", planners, "Planners, one row each")->capture_default_str();
    app->add_option("--views", views,
                    "Partial views: per object and planner also one row per view count, planned on a simulated "
                    "depth scan from that many views and evaluated on the model (e.g. 1,3,6)")
        ->delimiter(',');
    app->add_option("--top", cli.options.top,
                    "Rank the K best force-closure grasps by robust quality and report their mean robust FC rate "
                    "(0: none)")
        ->capture_default_str();
    app->add_option("--out,-o", out_dir, "Directory for table.md and table.csv")->capture_default_str();
    add_paper_options(app, &cli, false);
    app->add_flag("--quiet,-q", quiet, "No progress on stderr");
  }

  int run() {
    std::string err = finish_plan_cli(&cli);
    if (!err.empty()) return fail_usage(err);
    mg::TableOptions options;
    options.plan = cli.options;
    options.objects = objects;
    for (int v : views) {
      if (v < 1 || v > 1000) return fail_usage("--views: view counts must be in [1, 1000], got " + std::to_string(v));
    }
    options.views = views;
    options.planners.clear();
    for (const std::string& p : planners) {
      mg::PlannerKind kind;
      if (!mg::parse_planner_kind(p, &kind)) return fail_usage("--planners: unknown planner '" + p + "'");
      options.planners.push_back(kind);
    }
    for (const std::string& o : objects) {
      err = object_error(o);
      if (!err.empty()) return fail_usage("--objects: " + err);
    }
    std::error_code ec;
    if (!std::filesystem::is_directory(out_dir, ec)) return fail_usage("--out: '" + out_dir + "' is not a directory");
    mg::ProgressPrinter printer(quiet);
    std::vector<mg::TableRow> rows;
    const mg::Status status = mg::run_table(options, &rows, printer.callback(), &g_cancel);
    printer.finish();
    const std::string md = (std::filesystem::path(out_dir) / "table.md").string();
    const std::string csv = (std::filesystem::path(out_dir) / "table.csv").string();
    const std::string markdown = mg::table_markdown(rows, mg::approach_convention_name(options.plan.approach_axis),
                                                    options.plan.support_obstacle);
    int rc = report(mg::write_file_atomically(md, markdown), "");
    if (rc == 0) rc = report(mg::write_file_atomically(csv, mg::table_csv(rows)), "");
    if (rc != 0) return rc;
    std::fputs(markdown.c_str(), stdout);
    std::printf("\nwrote %s and %s\n", md.c_str(), csv.c_str());
    // Rows of plans stopped by --time-budget are kept with their status; the table is complete.
    if (status.code() == mg::StatusCode::kTimeout) {
      logger(quiet)->warn("{}", status.message());
      return 0;
    }
    return report(status, "");
  }
};

// ---- scan --------------------------------------------------------------------------------------

struct ScanCommand {
  std::string mesh, out, units = "m", up = "z";
  mg::DepthScanOptions scan;
  bool quiet = false;

  void setup(CLI::App* app) {
    app->add_option("MESH", mesh, "Mesh file or built-in object name")->required();
    app->add_option("--views", scan.num_views, "Number of viewpoints on a sphere around the object")->capture_default_str();
    app->add_option("--out,-o", out, "OctoMap file (.bt or .ot)")->required();
    app->add_option("--voxel", scan.octree_resolution, "OcTree leaf size [m]")->capture_default_str();
    app->add_option("--width", scan.camera.width, "Depth image width [pixels]")->capture_default_str();
    app->add_option("--height", scan.camera.height, "Depth image height [pixels]")->capture_default_str();
    app->add_option("--fov", scan.camera.fov_y, "Vertical field of view [rad]")->capture_default_str();
    app->add_option("--noise", scan.camera.range_noise_stddev, "Range noise standard deviation [m]")->capture_default_str();
    app->add_option("--distance", scan.distance, "Camera distance [m] (0: 2.5 x half the bbox diagonal)")->capture_default_str();
    app->add_option("--seed", scan.camera.seed, "Seed of the range noise")->capture_default_str();
    app->add_flag("--fill-interior", scan.fill_interior, "Mark voxels inside the mesh occupied");
    app->add_option("--units", units, "File units: m, cm, mm or metres per unit")->capture_default_str();
    app->add_option("--up", up, "Support plane normal in the file: x|y|z|-x|-y|-z")->capture_default_str();
    app->add_flag("--quiet,-q", quiet, "No summary on stdout");
  }

  int run() {
    std::string err = object_error(mesh);
    if (!err.empty()) return fail_usage("MESH" + err.substr(6));
    const std::string ext = std::filesystem::path(out).extension().string();
    if (ext != ".bt" && ext != ".ot") return fail_usage("--out: '" + out + "' must end in .bt or .ot");
    err = parent_dir_error(out, "--out");
    if (!err.empty()) return fail_usage(err);
    if (scan.num_views < 1) return fail_usage("--views: must be at least 1, got " + std::to_string(scan.num_views));
    if (!(scan.octree_resolution > 0.0) || !std::isfinite(scan.octree_resolution)) {
      return fail_usage("--voxel: must be positive, got " + std::to_string(scan.octree_resolution));
    }
    if (scan.camera.width < 1 || scan.camera.height < 1) return fail_usage("--width/--height: must be positive");
    if (!(scan.camera.fov_y > 0.0 && scan.camera.fov_y < 3.1)) return fail_usage("--fov: must be in (0, 3.1) rad");
    if (!(scan.camera.range_noise_stddev >= 0.0)) return fail_usage("--noise: must not be negative");
    mg::LoadOptions load;
    mg::Status s = mg::parse_units(units, &load.scale);
    if (!s.ok()) return fail_usage("--units: " + s.message());
    s = mg::parse_up_axis(up, &load.up);
    if (!s.ok()) return fail_usage("--up: " + s.message());
    mg::LoadedObject object;
    s = mg::load_object(mesh, load, &object);
    if (!s.ok()) return report(s, "");
    std::size_t points = 0;
    mg::OccupancyMap map;
    try {
      map = mg::simulate_depth_scan(object.mesh, scan, &points);
    } catch (const std::invalid_argument& e) {
      return fail_usage(e.what());
    }
    // The OctoMap writer takes a file name: write to a temporary name with the same extension.
    s = mg::write_file_atomically_with(out, [&](const std::string& temp) {
      const std::string named = temp + ext;
      mg::Status st = map.save(named);
      if (st.ok() && std::rename(named.c_str(), temp.c_str()) != 0) {
        st = mg::Status(mg::StatusCode::kIoError, "cannot write '" + out + "'");
      }
      if (!st.ok()) std::remove(named.c_str());
      return st;
    });
    if (!s.ok()) return report(s, "");
    if (!quiet) {
      std::printf("%s: %d views, %zu points, %zu occupied leaves at %.4f m -> %s\n", mesh.c_str(), scan.num_views,
                  points, map.occupied_leaf_count(), map.resolution(), out.c_str());
    }
    return 0;
  }
};

// ---- render ------------------------------------------------------------------------------------

struct RenderCommand {
  std::string input, out, view = "fig7";
  mg::RenderOptions render;

  void setup(CLI::App* app) {
    app->add_option("RESULT", input, "Result file written by `medial_grasp plan`")->required();
    app->add_option("--view", view, "fig1 (object and medial balls), fig2 (steps), fig7 (grasp quality)")
        ->capture_default_str();
    app->add_option("--out,-o", out, "PNG file")->required();
    app->add_option("--width", render.width, "Image width [pixels]")->capture_default_str();
    app->add_option("--height", render.height, "Image height [pixels]")->capture_default_str();
    app->add_option("--azimuth", render.azimuth_deg, "Camera azimuth about +z [deg]")->capture_default_str();
    app->add_option("--elevation", render.elevation_deg, "Camera elevation [deg]")->capture_default_str();
    app->add_option("--slice", render.slice, "Slice drawn in fig2 (-1: the richest)")->capture_default_str();
  }

  int run() {
    mg::FigureView v;
    if (!mg::parse_figure_view(view, &v)) return fail_usage("--view: unknown view '" + view + "' (fig1, fig2, fig7)");
    if (render.width < 16 || render.height < 16 || render.width > 16384 || render.height > 16384) {
      return fail_usage("--width/--height: must be within [16, 16384]");
    }
    std::string err = parent_dir_error(out, "--out");
    if (!err.empty()) return fail_usage(err);
    mg::PlanResult result;
    mg::Status s = mg::read_result_file(input, &result);
    if (!s.ok()) return report(s, "");
    s = mg::render_figure(result, v, out, render);
    if (!s.ok()) return report(s, input);
    return 0;
  }
};

// ---- bench -------------------------------------------------------------------------------------

struct BenchCommand {
  PlanCli cli;
  std::vector<std::string> objects;
  std::vector<std::string> planners{"medial", "surface-normal", "grid"};

  void setup(CLI::App* app) {
    app->add_option("--objects", objects, "Objects (default: the eight paper objects)");
    app->add_option("--planners", planners, "Planners")->capture_default_str();
    add_paper_options(app, &cli, false);
  }

  static double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
    return v[i];
  }

  int run() {
    std::string err = finish_plan_cli(&cli);
    if (!err.empty()) return fail_usage(err);
    const std::vector<std::string> objs = objects.empty() ? mg::paper_object_names() : objects;
    std::printf("%-14s %-15s %8s %8s %7s %7s %7s %7s %7s %8s %9s %9s %8s\n", "object", "planner", "cands", "FC", "load",
                "sample", "medial", "slices", "cands", "eval[s]", "med[ms]", "p90[ms]", "total");
    for (const std::string& object : objs) {
      err = object_error(object);
      if (!err.empty()) return fail_usage("--objects: " + err);
      for (const std::string& p : planners) {
        mg::PlanOptions o = cli.options;
        o.object = object;
        if (!mg::parse_planner_kind(p, &o.planner)) return fail_usage("--planners: unknown planner '" + p + "'");
        mg::PlanResult r;
        const mg::Status s = mg::plan(o, &r, {}, &g_cancel);
        if (!s.ok() && s.code() != mg::StatusCode::kTimeout) {
          std::printf("%-14s %-15s failed: %s\n", object.c_str(), p.c_str(), s.message().c_str());
          continue;
        }
        std::vector<double> ms;
        for (const auto& g : r.grasps) ms.push_back(g.time_ms);
        const auto& t = r.timing_s;
        std::printf("%-14s %-15s %8lld %8lld %7.3f %7.3f %7.3f %7.3f %7.3f %8.3f %9.3f %9.3f %8.3f\n", object.c_str(),
                    p.c_str(), static_cast<long long>(r.counts.evaluated), static_cast<long long>(r.counts.force_closure),
                    t.load, t.sampling, t.medial_axis, t.slices, t.candidates, t.evaluation, percentile(ms, 0.5),
                    percentile(ms, 0.9), t.total);
        std::fflush(stdout);
      }
    }
    return 0;
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  CLI::App app{"medial_grasp: grasp planning on the medial axis of 3-D objects (Przybylski, Asfour, Dillmann, "
               "IROS 2010)"};
  app.require_subcommand(1);
  PlanCommand plan_cmd;
  TableCommand table_cmd;
  ScanCommand scan_cmd;
  RenderCommand render_cmd;
  BenchCommand bench_cmd;
  CLI::App* plan_app = app.add_subcommand("plan", "Plan grasps for one object and write the result file");
  CLI::App* table_app = app.add_subcommand("table", "Reproduce the paper's Table I (table.md, table.csv)");
  CLI::App* scan_app = app.add_subcommand("scan", "Simulated depth scans of a mesh fused into an OctoMap");
  CLI::App* render_app = app.add_subcommand("render", "Draw a result file as the paper's Fig. 1, 2 or 7 (PNG)");
  CLI::App* bench_app = app.add_subcommand("bench", "Time every stage per object and planner (a table on stdout)");
  mg::ViewCommand view_cmd;
  CLI::App* view_app = app.add_subcommand("view", "Write an interactive 3-D page of result files (one offline HTML file)");
  view_cmd.setup(view_app);
  mg::ServeCommand serve_cmd;
  CLI::App* serve_app = app.add_subcommand("serve", "Run the planner's DDS components until SIGINT/SIGTERM");
  serve_cmd.setup(serve_app);
  mg::RequestCommand request_cmd;
  CLI::App* request_app = app.add_subcommand("request", "Send an object to a running `serve` and write the result file");
  request_cmd.setup(request_app);
  plan_cmd.setup(plan_app);
  table_cmd.setup(table_app);
  scan_cmd.setup(scan_app);
  render_cmd.setup(render_app);
  bench_cmd.setup(bench_app);
  if (argc > 1 && argv[1][0] != '-') {
    const std::string sub = argv[1];
    if (sub != "plan" && sub != "table" && sub != "scan" && sub != "render" && sub != "bench" && sub != "view" && sub != "serve" &&
        sub != "request") {
      return fail_usage("unknown subcommand '" + sub + "' (plan, table, scan, render, bench, view, serve, request; see --help)");
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail_usage(e.what());
  }
  try {
    if (plan_app->parsed()) return plan_cmd.run();
    if (table_app->parsed()) return table_cmd.run();
    if (scan_app->parsed()) return scan_cmd.run();
    if (render_app->parsed()) return render_cmd.run();
    if (bench_app->parsed()) return bench_cmd.run();
    if (view_app->parsed()) return view_cmd.run();
    if (serve_app->parsed()) return serve_cmd.run();
    if (request_app->parsed()) return request_cmd.run();
  } catch (const std::invalid_argument& e) {
    return fail_usage(e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: internal: %s\n", e.what());
    return kExitFailure;
  }
  return kExitUsage;
}
