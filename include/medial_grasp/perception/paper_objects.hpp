#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "medial_grasp/perception/triangle_mesh.hpp"

namespace medial_grasp {

/// One of the eight test objects of the paper (Fig. 1), built in code as a closed, outward-oriented
/// triangle mesh standing on z = 0 of its frame O, centred in x/y, with the paper's per-object
/// settings (§III). Sizes are pinned by Table I: the baseline casts rays from a 1 cm grid (2 cm for
/// the salad bowl) on the faces of the bounding box inflated by 1 cm, and Table I's baseline column
/// / 16 (8 rolls x 2 d_back) is the number of those rays that hit the object.
///
/// Dimensions (metres; baseline rays that hit, ours / paper target):
/// - bread_box: 0.108 x 0.080 x 0.165 standing on its end (§II-D.6), vertical sides
///   0.052, barrel-vaulted lid on +y                                              806 / 840
/// - prismatic_box: Toblerone-like triangular prism, side 0.049, 0.245 long (x)     526 / 532
/// - salt_can: cylinder d 0.078, h 0.115, 2 mm chamfers                            488 / 494
/// - detergent: rounded body 0.0975 x 0.063 x 0.171, neck d 0.033, cap to 0.219     796 / 792
/// - spray: body 0.083 x 0.055 x 0.157, neck d 0.026, trigger head 0.092 long
///   (overhanging +x) up to 0.226, trigger lever; three overlapping shells          732 / 700
/// - cup: open, d 0.077, h 0.086, wall 4 mm, floor 6 mm, D handle (tube r 5 mm) +x  408 / 418
/// - pitcher: open, d 0.105, h 0.162, wall 4 mm, D handle (tube r 8 mm) on +x      1004 / 969
/// - salad_bowl: open, d 0.34 at the rim, h 0.16, foot d 0.18, wall 6 mm, at 2 cm   856 / 853
/// Handles are separate closed tubes whose ends sit inside the vessel wall (no boolean union):
/// rays through the junction record a few crossings inside the 4 mm wall. Edges are at most
/// 5 mm along the surface (quad diagonals ~7 mm; 1 cm on the salad bowl); < 30k triangles.
/// The baseline grid: origins at lo + (extent - (n-1) s)/2 + i s, i < n = floor(extent/s) + 1, on
/// each face of the inflated box (count_baseline_rays). Checked by test_paper_objects.
struct PaperObject {
  /// Name as accepted wherever a file path is: "bread_box", "prismatic_box", "salt_can",
  /// "detergent", "spray", "cup", "pitcher", "salad_bowl".
  std::string name;
  /// Closed, outward-oriented mesh in the object frame O [m], edges of a few mm.
  TriangleMesh mesh;
  /// Surface sampling resolution rho of both planners [m] (0.01; 0.02 for the salad bowl).
  double resolution = 0.01;
  /// Retreat distances d_back after contact [m] (paper §III: 0 and 2.5 cm).
  std::vector<double> d_back{0.0, 0.025};
  /// d_back values for candidates at a handle [m] (pitcher: 7 and 8 cm; empty otherwise).
  std::vector<double> handle_d_back;
  /// Axis-aligned box around the handle in O [m] (min == max == 0 when there is no handle).
  Eigen::Vector3d handle_box_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d handle_box_max = Eigen::Vector3d::Zero();
  /// True for objects with an opening (cup, pitcher, salad bowl): inner-cylinder rays apply.
  bool open = false;
  /// Table I of the paper: baseline candidates (Berenson et al. [8]) and our method's candidates.
  int paper_baseline_candidates = 0;
  int paper_medial_candidates = 0;
  /// One line describing the shape and its dimensions.
  std::string description;
};

/// The eight names, in the paper's Table I order.
const std::vector<std::string>& paper_object_names();

/// True when `name` is one of paper_object_names().
bool is_paper_object(const std::string& name);

/// Builds the named object. Throws std::invalid_argument naming the unknown name and the valid ones.
PaperObject paper_object(const std::string& name);

/// Number of rays of the surface-normal baseline that hit `mesh`: a grid of spacing `spacing` on each
/// of the six faces of the bounding box inflated by `margin`, rays perpendicular to the face, first
/// hit only, summed over the six faces (Table I baseline / 16). Throws std::invalid_argument on an
/// empty mesh or spacing <= 0.
int count_baseline_rays(const TriangleMesh& mesh, double spacing, double margin = 0.01);

}  // namespace medial_grasp
