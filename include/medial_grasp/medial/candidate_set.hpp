#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "medial_grasp/interfaces/grasp_candidate.hpp"
#include "medial_grasp/interfaces/status.hpp"

namespace medial_grasp {

/// Output of a candidate planner (the medial-axis heuristics, the grid planner and the
/// surface-normal baseline): candidates with dense ids 0..n-1 and the counts the bench and the
/// result files report.
struct CandidateSet {
  /// Outcome: ok, or why no candidates could be produced (e.g. an empty medial axis).
  Status status;
  /// The candidates; candidates[i].id == i.
  std::vector<GraspCandidate> candidates;
  /// Candidates produced before the size filter (heuristic 7), d_back variants included.
  std::size_t generated = 0;
  /// Candidates dropped by heuristic 7's ray tests: wider than HandSpec::largest_ball_diameter,
  /// or (medial planner) an approach line that misses the object, or a thumb line that meets it
  /// where the rolled twin's does not (CandidateGeneratorOptions::choose_thumb_side).
  std::size_t filtered_by_size = 0;
  /// Kept candidates per heuristic.
  std::map<Heuristic, std::size_t> by_heuristic;
  /// Wall-clock times of the planner's stages [s], by stage name ("slicing", "mst",
  /// "classification", "generation", "size_filter", "rays", ...).
  std::map<std::string, double> stage_seconds;
};

}  // namespace medial_grasp
