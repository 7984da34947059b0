#pragma once

#include <string>
#include <vector>

#include "medial_grasp/interfaces/status.hpp"
#include "medial_grasp/pipeline/plan_options.hpp"
#include "medial_grasp/pipeline/plan_result.hpp"
#include "medial_grasp/pipeline/progress.hpp"

namespace medial_grasp {

/// The paper's own Table I numbers for one object: candidates and force-closure percentage of the
/// medial-axis planner and of the baseline (Berenson et al.).
struct PaperTableEntry {
  std::string object;
  int medial_candidates = 0;
  double medial_fc_percent = 0.0;
  int baseline_candidates = 0;
  double baseline_fc_percent = 0.0;
};

/// Table I of the paper, in its row order (bread box ... salad bowl).
const std::vector<PaperTableEntry>& paper_table();
/// The entry for `object`, or null when the paper has none.
const PaperTableEntry* find_paper_entry(const std::string& object);

/// Two hand poses are near-identical when their positions are closer than `distance` [m] and
/// their orientations differ by less than `angle` [rad].
struct DistinctOptions {
  double distance = 0.01;
  double angle = 0.17453292519943295;  // 10 degrees
};

/// Number of force-closure grasps left after greedily merging near-identical hand poses (in
/// candidate order: a grasp is kept when it is not near-identical to an earlier kept one).
std::size_t count_distinct_force_closure(const std::vector<GraspRecord>& grasps,
                                         const DistinctOptions& options = {});

/// Evaluation time [s] spent, in candidate order on one core (sum of time_ms), until the n-th
/// force-closure grasp was found; negative when fewer than n grasps are force closure.
double time_to_first_force_closure(const std::vector<GraspRecord>& grasps, std::size_t n = 10);

/// One row of the reproduced Table I (one object, one planner).
struct TableRow {
  std::string object;
  std::string planner;
  /// "ok", or the status code name of a failed / partial plan.
  std::string status = "ok";
  std::int64_t candidates = 0;
  std::int64_t force_closure = 0;
  double fc_percent = 0.0;
  /// Force-closure grasps with no hand link below the support plane (GraspRecord::touches_support
  /// false), and their percentage of the evaluated candidates: what would be left if the support
  /// were an obstacle. The evaluator, as the paper's, has no table; it only flags the grasps that
  /// reach through it.
  std::int64_t clear_force_closure = 0;
  double clear_fc_percent = 0.0;
  /// The paper's candidates and force-closure percentage for this planner (-1 when none: the grid
  /// planner and objects outside the paper).
  double paper_candidates = -1.0;
  double paper_fc_percent = -1.0;
  /// Force-closure grasps per CPU-second of the whole plan (every thread's CPU time).
  double fc_per_cpu_second = 0.0;
  /// Process CPU time of the plan [s].
  double cpu_seconds = 0.0;
  /// Wall time of the plan [s].
  double wall_seconds = 0.0;
  /// Force-closure grasps after merging near-identical hand poses.
  std::int64_t distinct_force_closure = 0;
  /// Single-core evaluation time to the first 10 force-closure grasps [s] (-1: fewer than 10).
  double time_to_10_fc_s = -1.0;
  /// Median L1 epsilon of the force-closure grasps (0 when there is none).
  double median_epsilon = 0.0;
  /// Mean robust force-closure rate of the top grasps (PlanOptions::top, ranked by robust
  /// quality), in [0, 1]; -1 when not computed or no grasp is force closure.
  double robust_top_fc = -1.0;
  /// Number of top grasps behind robust_top_fc.
  std::int64_t robust_top_count = 0;
  /// 0: planned on the model; n > 0: planned on a simulated depth scan from n views and evaluated
  /// on the model (PlanOptions::depth_views).
  int views = 0;
};

/// Options of run_table().
struct TableOptions {
  /// Objects (built-in names or files); empty: the eight paper objects.
  std::vector<std::string> objects;
  /// Planners, one row each per object.
  std::vector<PlannerKind> planners{PlannerKind::kMedial, PlannerKind::kSurfaceNormal, PlannerKind::kGrid};
  /// Options shared by every plan (object, planner and depth_views are overwritten).
  PlanOptions plan;
  /// Partial views: besides the row planned on the model, one row per entry planned on a
  /// simulated depth scan from that many views (each > 0) and evaluated on the model.
  std::vector<int> views;
  DistinctOptions distinct;
};

/// Plans every object with every planner and fills one row per pair. A plan that fails gives a
/// row with its status and the table goes on; the returned status is the first failure (or ok).
Status run_table(const TableOptions& options, std::vector<TableRow>* rows,
                 const ProgressCallback& progress = {}, const CancellationToken* cancel = nullptr);

/// Median of the L1 epsilons of the force-closure grasps (0 when none is force closure).
double median_force_closure_epsilon(const std::vector<GraspRecord>& grasps);

/// Median over objects of fc_percent(planner) / fc_percent(reference) among the rows with the
/// given `views`; an object where the reference finds none counts as infinity when `planner` finds
/// some and is left out when neither does. NaN when no object has both rows.
double median_fc_ratio(const std::vector<TableRow>& rows, const std::string& planner,
                       const std::string& reference, int views = 0);

/// Issue 10's per-object Table I goals for one object planned on the model (views 0): the medial
/// planner against the paper's own numbers.
struct TableGoal {
  std::string object;
  /// Medial FC % at least the paper's.
  bool fc_percent = false;
  /// FC %(medial) / FC %(baseline) at least the paper's ratio (infinite when our baseline finds
  /// none and the medial planner some).
  bool ratio = false;
  /// Medial candidates within 0.5-2x of the paper's.
  bool count = false;
  /// |FC %(baseline) - the paper's baseline FC %| [percentage points]: how comparable our
  /// evaluator is to the paper's.
  double baseline_difference = 0.0;
};

/// One TableGoal per object that has ok rows for `medial` and `baseline` planned on the model and
/// paper numbers for both; in row order. Empty when there is none.
std::vector<TableGoal> table_goals(const std::vector<TableRow>& rows, const std::string& medial = "medial",
                                   const std::string& baseline = "surface-normal");

/// The table as Markdown (paper numbers side by side) and as CSV with a header line.
/// `approach_axis` (approach_convention_name of TableOptions::plan) is stated under the title, and
/// so is `on_table` (PlanOptions::support_obstacle: evaluated with the support plane as a table,
/// where FC clear % equals FC %).
std::string table_markdown(const std::vector<TableRow>& rows, const std::string& approach_axis = "palm_normal",
                           bool on_table = false);
std::string table_csv(const std::vector<TableRow>& rows);

/// Columns of table_csv(), in order.
const std::vector<std::string>& table_csv_columns();

}  // namespace medial_grasp
