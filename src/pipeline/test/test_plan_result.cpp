// summary_line(): the one line `plan` and `request` print.
#include <gtest/gtest.h>

#include "medial_grasp/pipeline/plan_result.hpp"

namespace mg = medial_grasp;

namespace {

mg::PlanResult result_with(std::int64_t generated, std::int64_t filtered, std::int64_t force_closure) {
  mg::PlanResult r;
  r.object.name = "pitcher";
  r.planner = "medial";
  r.timing_s.total = 0.25;
  r.counts.slices = 17;
  r.counts.clusters = {{"preference_direction", 1}, {"unclassified", 16}};
  r.counts.generated = generated;
  r.counts.filtered_by_size = filtered;
  r.counts.candidates = generated - filtered;
  r.counts.evaluated = generated - filtered;
  r.counts.force_closure = force_closure;
  return r;
}

TEST(SummaryLine, GivesCountsPercentageAndTime) {
  EXPECT_EQ(mg::summary_line(result_with(20, 4, 4), " over DDS"),
            "pitcher medial: 16 candidates, 4 force closure (25.0 %) in 0.25 s over DDS");
}

TEST(SummaryLine, NoCandidateLeftSaysWhatHeuristicSevenDropped) {
  EXPECT_EQ(mg::summary_line(result_with(16, 16, 0)),
            "pitcher medial: 0 candidates, 0 force closure (0.0 %) in 0.25 s -- the heuristics generated 16, "
            "heuristic 7 dropped 16 (size limits, thumb side)");
}

TEST(SummaryLine, NoCandidateGeneratedListsTheClusters) {
  EXPECT_EQ(mg::summary_line(result_with(0, 0, 0)),
            "pitcher medial: 0 candidates, 0 force closure (0.0 %) in 0.25 s -- no structure gave a candidate "
            "(17 slices; clusters: preference_direction 1, unclassified 16)");
}

TEST(SummaryLine, OtherPlannersNameTheirSizeFilter) {
  mg::PlanResult r = result_with(12, 12, 0);
  r.planner = "grid";
  EXPECT_EQ(mg::summary_line(r),
            "pitcher grid: 0 candidates, 0 force closure (0.0 %) in 0.25 s -- generated 12, the size filter dropped 12");
}

}  // namespace
