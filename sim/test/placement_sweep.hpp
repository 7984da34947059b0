// Shared by the placement sweeps (test_pinch_placement.cpp, test_flat_top_placement.cpp): how
// many of a handful of grasps close with the target rested against pinched, over a range of sizes.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "medial_grasp/sim/hand_model.hpp"

namespace medial_grasp::test {

/// Gap between the thumb's pad and a rested object [m] (CandidateGeneratorOptions::thumb_clearance).
constexpr double kThumbClearance = 0.01;

/// Where a sweep puts the target: where the approach convention leaves it (rested against the
/// thumb with the palm normal, on the structure with the gcp frame), or moved the hand's
/// pinch_shift towards the fingertips.
enum class Placement { kRested, kPinched };

/// The sweeps' fixture, one instance per approach convention: the right ARMAR-III hand of sim/models, its HandSpec under
/// the convention, and the closing counts of its sweep().
class PlacementSweepTest : public ::testing::TestWithParam<ApproachConvention> {
 protected:
  void load_hand() {
    const Status s = HandModel::load(std::string(MEDIAL_GRASP_MODELS_SOURCE_DIR) + "/armar3_hand.hand.json", &hand_);
    ASSERT_TRUE(s.ok()) << s.to_string();
    spec_ = hand_.description().to_hand_spec(GetParam());
  }
  const char* convention_name() const {
    return GetParam() == ApproachConvention::kPalmNormal ? "palm normal" : "gcp frame";
  }
  /// Runs `closing(hand, convention, size, placement)` for every size into rested_ and pinched_,
  /// printing one line per size under `title`.
  template <typename Closing>
  void sweep(const std::string& title, const std::vector<double>& sizes, Closing closing) {
    std::printf("%s\n", title.c_str());
    for (double size : sizes) {
      rested_.push_back(closing(hand_, GetParam(), size, Placement::kRested));
      pinched_.push_back(closing(hand_, GetParam(), size, Placement::kPinched));
      std::printf("  %.3f  %d  %d\n", size, rested_.back(), pinched_.back());
    }
  }
  HandModel hand_;
  HandSpec spec_;
  std::vector<int> rested_, pinched_;
};

}  // namespace medial_grasp::test
