#include "medial_grasp/pipeline/plan_result.hpp"

#include <cstdio>

namespace medial_grasp {

std::string summary_line(const PlanResult& result, const std::string& context) {
  const PlanCounts& n = result.counts;
  const double percent =
      n.evaluated > 0 ? 100.0 * static_cast<double>(n.force_closure) / static_cast<double>(n.evaluated) : 0.0;
  char head[160];
  std::snprintf(head, sizeof(head), ": %lld candidates, %lld force closure (%.1f %%) in %.2f s",
                static_cast<long long>(n.evaluated), static_cast<long long>(n.force_closure), percent,
                result.timing_s.total);
  std::string line = result.object.name + " " + result.planner + head + context;
  if (n.candidates > 0) return line;
  const bool medial = result.planner == "medial";
  if (n.generated > 0) {
    return line + " -- " + (medial ? "the heuristics generated " : "generated ") + std::to_string(n.generated) +
           (medial ? ", heuristic 7 dropped " : ", the size filter dropped ") + std::to_string(n.filtered_by_size) +
           (medial ? " (size limits, thumb side)" : "");
  }
  if (!medial) return line;
  std::string classes;
  for (const auto& [name, count] : n.clusters) {
    classes += (classes.empty() ? "" : ", ") + name + " " + std::to_string(count);
  }
  return line + " -- no structure gave a candidate (" + std::to_string(n.slices) + " slices; clusters: " +
         (classes.empty() ? "none" : classes) + ")";
}

}  // namespace medial_grasp
