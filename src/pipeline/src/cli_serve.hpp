#pragma once

// The `medial_grasp serve` and `medial_grasp request` subcommands (issue 8).

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "medial_grasp/pipeline/plan_options.hpp"

namespace medial_grasp {

/// `medial_grasp serve [--components LIST] [--workers N] [--domain D]`: runs the chosen
/// components (default all four; grasp_evaluator N times) in this process until SIGINT or
/// SIGTERM, then stops them cleanly and exits 0. Prints "serving ..." on stdout once every
/// component has started. Exit 2 for bad options ("error: ..."), 1 when DDS refuses to start.
struct ServeCommand {
  std::vector<std::string> components;
  int workers = 1;
  int domain = -1;
  bool localhost = false;
  bool no_shm = false;
  std::string out_dir;
  int heartbeat_ms = 250;
  int worker_lease_ms = 1000;
  std::string instance;
  bool list = false;
  bool verbose = false;
  std::string security;  ///< --security off|enforce (empty: MEDIAL_GRASP_SECURITY).
  std::string keystore;  ///< --keystore DIR (empty: MEDIAL_GRASP_KEYSTORE).
  std::string enclave;   ///< --enclave NAME (empty: MEDIAL_GRASP_ENCLAVE, else a default per component set).
  int test_drop_percent = 0;  ///< Hidden --test-drop-percent P: ComponentOptions::test_drop_percent (tests).

  /// Declares the options on `app`.
  void setup(CLI::App* app);
  /// Runs after parsing; returns the exit status.
  int run() const;
};

/// `medial_grasp request OBJECT [--domain D] [--out FILE.json] [--timeout S]`: publishes an
/// ObjectRequest (built-in objects by name, mesh and OctoMap files inline so that remote servers
/// need no file), collects the answer of a running `serve` and writes the same result file `plan` writes
/// for the same options (timings aside). Waits for --workers evaluators before sending. Exit 0 on
/// success, 2 for bad input (also when the server rejects the object), 1 on timeout or failure.
struct RequestCommand {
  PlanOptions options;
  std::string planner = "medial";
  std::string approach_axis = "palm_normal";
  std::string units = "m";
  double resolution = 0.0, d_thresh = 0.0, d_cut = 0.0, slice_spacing = 0.0, baseline_spacing = 0.0;
  bool no_jitter = false;
  int domain = -1;
  bool localhost = false;
  bool no_shm = false;
  std::string out;
  double timeout_s = 120.0;
  int workers = 1;
  bool quiet = false;
  std::string security;  ///< --security off|enforce (empty: MEDIAL_GRASP_SECURITY).
  std::string keystore;  ///< --keystore DIR (empty: MEDIAL_GRASP_KEYSTORE).
  std::string enclave;   ///< --enclave NAME (empty: MEDIAL_GRASP_ENCLAVE, else /medial_grasp/client).

  /// Declares the options on `app`.
  void setup(CLI::App* app);
  /// Runs after parsing; returns the exit status.
  int run();
};

}  // namespace medial_grasp
