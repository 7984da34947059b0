#include "medial_grasp/pipeline/table.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "medial_grasp/pipeline/pipeline.hpp"
#include "medial_grasp/perception/paper_objects.hpp"

namespace medial_grasp {
namespace {

double process_cpu_seconds() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string or_dash(double v, int digits) { return v < 0.0 ? "-" : fixed(v, digits); }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

const std::vector<PaperTableEntry>& paper_table() {
  static const std::vector<PaperTableEntry> table = {
      {"bread_box", 632, 86.2, 13440, 15.5},  {"prismatic_box", 1344, 90.7, 8512, 36.0},
      {"salt_can", 2144, 96.9, 7904, 45.7},   {"detergent", 1996, 65.9, 12672, 26.2},
      {"spray", 1304, 55.1, 11200, 21.2},     {"cup", 1428, 59.5, 6688, 37.0},
      {"pitcher", 1124, 47.0, 15504, 25.9},   {"salad_bowl", 504, 68.5, 13648, 4.5}};
  return table;
}

const PaperTableEntry* find_paper_entry(const std::string& object) {
  for (const PaperTableEntry& e : paper_table()) {
    if (e.object == object) return &e;
  }
  return nullptr;
}

std::size_t count_distinct_force_closure(const std::vector<GraspRecord>& grasps,
                                         const DistinctOptions& options) {
  std::vector<const GraspRecord*> kept;
  for (const GraspRecord& g : grasps) {
    if (!g.force_closure) continue;
    bool duplicate = false;
    for (const GraspRecord* k : kept) {
      if ((k->hand_pose.position - g.hand_pose.position).norm() < options.distance &&
          k->hand_pose.rotation.angularDistance(g.hand_pose.rotation) < options.angle) {
        duplicate = true;
        break;
      }
    }
    if (!duplicate) kept.push_back(&g);
  }
  return kept.size();
}

double time_to_first_force_closure(const std::vector<GraspRecord>& grasps, std::size_t n) {
  if (n == 0) return 0.0;
  double ms = 0.0;
  std::size_t found = 0;
  for (const GraspRecord& g : grasps) {
    ms += g.time_ms;
    if (g.force_closure && ++found == n) return ms / 1000.0;
  }
  return -1.0;
}

double median_force_closure_epsilon(const std::vector<GraspRecord>& grasps) {
  std::vector<double> eps;
  for (const GraspRecord& g : grasps) {
    if (g.force_closure) eps.push_back(g.epsilon);
  }
  if (eps.empty()) return 0.0;
  std::sort(eps.begin(), eps.end());
  const std::size_t n = eps.size();
  return n % 2 == 1 ? eps[n / 2] : 0.5 * (eps[n / 2 - 1] + eps[n / 2]);
}

double median_fc_ratio(const std::vector<TableRow>& rows, const std::string& planner,
                       const std::string& reference, int views) {
  std::vector<double> ratios;
  for (const TableRow& a : rows) {
    if (a.planner != planner || a.views != views || a.status != "ok") continue;
    for (const TableRow& b : rows) {
      if (b.object != a.object || b.planner != reference || b.views != views || b.status != "ok") continue;
      if (b.fc_percent > 0.0) {
        ratios.push_back(a.fc_percent / b.fc_percent);
      } else if (a.fc_percent > 0.0) {
        ratios.push_back(std::numeric_limits<double>::infinity());
      }
      break;
    }
  }
  if (ratios.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(ratios.begin(), ratios.end());
  const std::size_t n = ratios.size();
  return n % 2 == 1 ? ratios[n / 2] : 0.5 * (ratios[n / 2 - 1] + ratios[n / 2]);
}

std::vector<TableGoal> table_goals(const std::vector<TableRow>& rows, const std::string& medial,
                                   const std::string& baseline) {
  std::vector<TableGoal> goals;
  for (const TableRow& m : rows) {
    if (m.planner != medial || m.views != 0 || m.status != "ok" || m.paper_fc_percent < 0.0 ||
        m.paper_candidates <= 0.0) {
      continue;
    }
    for (const TableRow& b : rows) {
      if (b.object != m.object || b.planner != baseline || b.views != 0 || b.status != "ok" ||
          b.paper_fc_percent <= 0.0) {
        continue;
      }
      TableGoal g;
      g.object = m.object;
      g.fc_percent = m.fc_percent >= m.paper_fc_percent;
      const double ours = b.fc_percent > 0.0 ? m.fc_percent / b.fc_percent
                          : m.fc_percent > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
      g.ratio = ours >= m.paper_fc_percent / b.paper_fc_percent;
      const double count = static_cast<double>(m.candidates) / m.paper_candidates;
      g.count = count >= 0.5 && count <= 2.0;
      g.baseline_difference = std::abs(b.fc_percent - b.paper_fc_percent);
      goals.push_back(g);
      break;
    }
  }
  return goals;
}

Status run_table(const TableOptions& options, std::vector<TableRow>* rows,
                 const ProgressCallback& progress, const CancellationToken* cancel) {
  rows->clear();
  const std::vector<std::string> objects = options.objects.empty() ? paper_object_names() : options.objects;
  std::vector<int> views{0};
  for (int v : options.views) {
    if (v <= 0) return Status(StatusCode::kInvalidInput, "table: view counts must be positive, got " + std::to_string(v));
    views.push_back(v);
  }
  Status first_failure;
  for (const std::string& object : objects) {
    for (int view_count : views) {
    for (PlannerKind planner : options.planners) {
      if (cancel != nullptr && cancel->cancelled()) return Status(StatusCode::kCancelled, "table cancelled");
      PlanOptions plan_options = options.plan;
      plan_options.object = object;
      plan_options.planner = planner;
      plan_options.depth_views = view_count;
      PlanResult result;
      const double cpu0 = process_cpu_seconds();
      const auto wall0 = std::chrono::steady_clock::now();
      const Status status = plan(plan_options, &result, progress, cancel);
      TableRow row;
      row.object = result.object.name.empty() ? object : result.object.name;
      row.planner = planner_kind_name(planner);
      row.cpu_seconds = process_cpu_seconds() - cpu0;
      row.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      row.status = status_code_name(status.code());
      row.views = view_count;
      if (!status.ok() && first_failure.ok()) {
        first_failure = Status(status.code(), object + " (" + row.planner + (view_count > 0 ? ", " + std::to_string(view_count) + " views" : "") + "): " + status.message());
      }
      row.median_epsilon = median_force_closure_epsilon(result.grasps);
      if (!result.top.empty()) {
        double sum = 0.0;
        for (std::int64_t id : result.top) sum += result.grasps[static_cast<std::size_t>(id)].robust->fc_rate;
        row.robust_top_count = static_cast<std::int64_t>(result.top.size());
        row.robust_top_fc = sum / static_cast<double>(result.top.size());
      }
      row.candidates = result.counts.evaluated;
      row.force_closure = result.counts.force_closure;
      row.fc_percent = row.candidates > 0 ? 100.0 * static_cast<double>(row.force_closure) / static_cast<double>(row.candidates) : 0.0;
      for (const GraspRecord& g : result.grasps) row.clear_force_closure += g.force_closure && !g.touches_support;
      row.clear_fc_percent = row.candidates > 0 ? 100.0 * static_cast<double>(row.clear_force_closure) /
                                                      static_cast<double>(row.candidates)
                                                : 0.0;
      row.fc_per_cpu_second = row.cpu_seconds > 0.0 ? static_cast<double>(row.force_closure) / row.cpu_seconds : 0.0;
      row.distinct_force_closure = static_cast<std::int64_t>(count_distinct_force_closure(result.grasps, options.distinct));
      row.time_to_10_fc_s = time_to_first_force_closure(result.grasps, 10);
      if (const PaperTableEntry* paper = find_paper_entry(row.object)) {
        if (planner == PlannerKind::kMedial) {
          row.paper_candidates = paper->medial_candidates;
          row.paper_fc_percent = paper->medial_fc_percent;
        } else if (planner == PlannerKind::kSurfaceNormal) {
          row.paper_candidates = paper->baseline_candidates;
          row.paper_fc_percent = paper->baseline_fc_percent;
        }
      }
      rows->push_back(row);
    }
    }
  }
  return first_failure;
}

const std::vector<std::string>& table_csv_columns() {
  static const std::vector<std::string> columns = {
      "object", "planner", "status", "candidates", "force_closure", "fc_percent", "paper_candidates",
      "paper_fc_percent", "fc_per_cpu_second", "cpu_seconds", "wall_seconds", "distinct_force_closure",
      "time_to_10_fc_s", "median_epsilon", "robust_top_fc", "robust_top_count", "views", "clear_fc_percent"};
  return columns;
}

std::string table_csv(const std::vector<TableRow>& rows) {
  std::ostringstream out;
  const auto& columns = table_csv_columns();
  for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << "\n";
  for (const TableRow& r : rows) {
    out << csv_field(r.object) << ',' << r.planner << ',' << r.status << ',' << r.candidates << ','
        << r.force_closure << ',' << fixed(r.fc_percent, 2) << ',' << or_dash(r.paper_candidates, 0) << ','
        << or_dash(r.paper_fc_percent, 1) << ',' << fixed(r.fc_per_cpu_second, 2) << ','
        << fixed(r.cpu_seconds, 3) << ',' << fixed(r.wall_seconds, 3) << ',' << r.distinct_force_closure << ','
        << or_dash(r.time_to_10_fc_s, 4) << ',' << fixed(r.median_epsilon, 4) << ',' << or_dash(r.robust_top_fc, 3)
        << ',' << r.robust_top_count << ',' << r.views << ',' << fixed(r.clear_fc_percent, 2) << "\n";
  }
  return out.str();
}

std::string table_markdown(const std::vector<TableRow>& rows, const std::string& approach_axis, bool on_table) {
  std::ostringstream out;
  out << "# Table I reproduced\n\n"
      << "Hand axis moved along the approach direction: " << approach_axis
      << (approach_axis == "gcp" ? " (the hand model's grasp centre point frame, axis and point).\n\n"
                                 : " (the palm normal, Berenson et al.).\n\n")
      << (on_table ? "Evaluated on a table (--table): the support plane is an obstacle to the hand, unlike the "
                     "paper's scene, so every FC grasp is clear of it.\n\n"
                   : "")
      << "Candidates and force-closure (FC) percentage per planner, side by side with the paper's own\n"
      << "numbers (Przybylski et al., Table I; `-` where the paper has none). FC % is over every evaluated\n"
      << "candidate (both d_back values); median eps is the median L1 epsilon of the FC grasps. FC/CPU-s\n"
      << "counts every thread's CPU time of the whole plan; distinct FC merges hand poses closer than 1 cm\n"
      << "and 10 deg; t(10 FC) is single-core evaluation time, in candidate order, to the 10th FC grasp;\n"
      << "robust top FC is the mean robust FC rate of the best grasps by robust quality (their number in\n"
      << "brackets; `-` when not asked for with --top). FC clear % counts only the FC grasps with no hand\n"
      << (on_table ? "link below the support plane.\n\n"
                   : "link below the support plane (the evaluator, like the paper's, has no table and flags them).\n\n")
      << "| object | planner | candidates | FC % | FC clear % | paper candidates | paper FC % | median eps | FC/CPU-s | distinct FC | "
         "t(10 FC) [s] | robust top FC | status |\n"
      << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  auto robust = [](const TableRow& r) {
    return r.robust_top_fc < 0.0 ? std::string("-") : fixed(r.robust_top_fc, 2) + " (" + std::to_string(r.robust_top_count) + ")";
  };
  std::vector<int> views;
  std::vector<std::string> planners;
  for (const TableRow& r : rows) {
    if (std::find(views.begin(), views.end(), r.views) == views.end()) views.push_back(r.views);
    if (std::find(planners.begin(), planners.end(), r.planner) == planners.end()) planners.push_back(r.planner);
    if (r.views != 0) continue;
    out << "| " << r.object << " | " << r.planner << " | " << r.candidates << " | " << fixed(r.fc_percent, 1)
        << " | " << fixed(r.clear_fc_percent, 1) << " | " << or_dash(r.paper_candidates, 0) << " | " << or_dash(r.paper_fc_percent, 1) << " | "
        << fixed(r.median_epsilon, 3) << " | " << fixed(r.fc_per_cpu_second, 1) << " | " << r.distinct_force_closure
        << " | " << or_dash(r.time_to_10_fc_s, 3) << " | " << robust(r) << " | " << r.status << " |\n";
  }
  std::sort(views.begin(), views.end());
  if (views.size() > 1 || (views.size() == 1 && views[0] != 0)) {
    out << "\n## Partial views\n\n"
        << "Planned on a simulated depth scan from n views (unseen cells inside the box the views saw are\n"
        << "solid), evaluated on the model; `model` is the row planned on the model itself.\n\n"
        << "| object | planner | views | candidates | FC % | FC % on the model | median eps | distinct FC | robust top FC | status |\n"
        << "|---|---|---:|---:|---:|---:|---:|---:|---:|---|\n";
    for (const TableRow& r : rows) {
      if (r.views == 0) continue;
      std::string model = "-";
      for (const TableRow& m : rows) {
        if (m.views == 0 && m.object == r.object && m.planner == r.planner) model = fixed(m.fc_percent, 1);
      }
      out << "| " << r.object << " | " << r.planner << " | " << r.views << " | " << r.candidates << " | "
          << fixed(r.fc_percent, 1) << " | " << model << " | " << fixed(r.median_epsilon, 3) << " | "
          << r.distinct_force_closure << " | " << robust(r) << " | " << r.status << " |\n";
    }
  }
  const std::string baseline = planner_kind_name(PlannerKind::kSurfaceNormal);
  bool header = false;
  for (int v : views) {
    for (const std::string& p : planners) {
      if (p == baseline) continue;
      const double ratio = median_fc_ratio(rows, p, baseline, v);
      if (std::isnan(ratio)) continue;
      if (!header) {
        out << "\n## FC % against the baseline\n\nMedian over objects of FC %(planner) / FC %(" << baseline << "):\n\n";
        header = true;
      }
      out << "- " << p << (v == 0 ? std::string(", on the model") : ", " + std::to_string(v) + (v == 1 ? " view" : " views")) << ": "
          << (std::isinf(ratio) ? std::string("inf") : fixed(ratio, 2)) << "\n";
    }
  }
  const std::vector<TableGoal> goals = table_goals(rows);
  if (!goals.empty()) {
    out << "\n## Table I goals\n\n"
        << "Per paper object (issue 10): medial FC % at least the paper's, FC %(medial) / FC %(baseline) at\n"
        << "least the paper's ratio, medial candidates within 0.5-2x of the paper's; and how far our\n"
        << "baseline's FC % is from the paper's baseline column.\n\n"
        << "| object | FC % | ratio | count | baseline off by [points] |\n|---|---|---|---|---:|\n";
    int met = 0, within = 0;
    double difference = 0.0;
    auto mark = [](bool ok) { return ok ? "met" : "-"; };
    for (const TableGoal& g : goals) {
      met += g.fc_percent + g.ratio + g.count;
      within += g.baseline_difference <= 10.0;
      difference += g.baseline_difference;
      out << "| " << g.object << " | " << mark(g.fc_percent) << " | " << mark(g.ratio) << " | " << mark(g.count) << " | "
          << fixed(g.baseline_difference, 1) << " |\n";
    }
    const std::size_t n = goals.size();
    out << "\nGoals met: " << met << " of " << 3 * n << ". Baseline within 10 points of the paper on " << within
        << " of " << n << " objects (mean difference " << fixed(difference / static_cast<double>(n), 1) << " points).\n";
  }
  return out.str();
}

}  // namespace medial_grasp
