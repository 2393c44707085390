// SPDX-License-Identifier: MIT
#pragma once
// The repose-angle measurement operator of the repose-funnel experiment
// (shared/design/experiments.md; the seed paper's Section 3.3 and Figure 7), for simulated
// piles and, through photo.hpp, for photos of real piles.
//
// From a binary side silhouette onward there is one code path, measure_profile():
//   silhouette -> the pile's connected component standing on the base
//   -> split at the axis into left and right halves
//   -> outer boundary contour: per image row, the outermost pile pixel on each side (why rows
//      and not column-wise heights: a flank is a monotone function h(r), so it is equally the
//      function r(h) that one point per row samples; the fit window is a band of heights, so
//      with rows it selects points by the regressor and the fit of u on h stays unbiased,
//      whereas heights per column chosen by their own value would be a truncated regression,
//      biased flat. Rows are fewer than columns below 45 deg, but a pile still spans
//      H / pixel >= 4 H / R of them. The sector fit below starts from r bins and so fits h(r),
//      choosing its bins by r for the same reason.)
//   -> least-squares line through the boundary points whose heights lie in the fit window
//      (10 % .. 90 % of the pile height by default, never below the toe exclusion height)
//   -> angle = atan|k| per side, k = dh/du of the fitted line; mean of left and right.
// A simulated pile adds what only the 3-D particle set allows: the angle of the top surface in
// azimuthal sectors (insensitive to the view direction) and the packing of the pile's core.
//
// Units: lengths m, angles degrees (as the observable files), densities kg/m^3.
// Coordinates of the profile: u = signed horizontal distance from the axis in the image plane
// (negative = left half), h = height above the base. Sector profiles use r = horizontal
// distance from the axis (>= 0).
#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "tilth/experiments/image.hpp"
#include "tilth/experiments/silhouette.hpp"
#include "tilth/types.hpp"

namespace tilth::experiments {

inline constexpr double not_measured = std::numeric_limits<double>::quiet_NaN();

// A value with its spread, as in the observable files: sd is NaN where the operator cannot
// estimate one (written as `sd: null`), n is the number of values it combines. A censored
// value (`bound: lower` in a file) is a lower bound: the experiment reached its limit before
// the event it waits for (a lump that has not slid when the plate reaches max_angle), so the
// quantity exceeds `value`; a mean over repeats with one such value is a lower bound too.
struct Estimate {
  double value = not_measured;
  double sd = not_measured;
  int n = 0;
  bool lower_bound = false;
};

enum class PileSides { both, left, right };

// The fit window and what counts as the pile, shared by the silhouette and the sector fits.
struct ProfileOptions {
  // Fit window as fractions of the pile height: the apex is rounded and the foot curves, so
  // the paper's "whole contour" is narrowed to the straight part. 0 <= low < high <= 1.
  double window_low = 0.10;
  double window_high = 0.90;
  // No boundary point below this height (m) enters a fit: a free-flowing pile spreads a
  // monolayer toe far beyond the flank that would drag the line flat by several degrees.
  // nullopt: two mean particle diameters for a simulated pile; 0 for a photo (grain size
  // unknown; give it when known).
  std::optional<double> toe_exclusion_height;
  PileSides sides = PileSides::both;
  // The pile is the largest connected set of pixels reaching within this many rows of the
  // base line (photos: a shadow or a blurred foot may leave a row or two of gap).
  int base_contact_rows = 2;
};

// One point of the outer boundary contour: the outer edge of the outermost pile pixel of an
// image row on one side (u, m, signed), at the height of the row's centre (h, m).
struct BoundaryPoint {
  double u = 0.0;
  double h = 0.0;
  bool in_window = false;  // used by the fit
};

// The fit of one side (flank) of the silhouette.
struct FlankFit {
  PileSides side = PileSides::left;  // left or right
  std::vector<BoundaryPoint> boundary;  // every row of this side, top to bottom
  std::size_t n_fit = 0;               // boundary points in the fit window
  // The least-squares line, fitted as u = run_intercept + run_per_rise * h: the window selects
  // rows by height, so height is the regressor and the selection cannot bias the slope (a fit
  // of h on u with points chosen by h would be a truncated regression, biased flat).
  double run_intercept = not_measured;  // m: u where the line meets the base (h = 0)
  double run_per_rise = not_measured;   // du/dh
  // The same line as the paper writes it, h = k u + b: k = dh/du (> 0 on the left flank,
  // < 0 on the right), b = h where the line crosses the axis (m).
  double slope = not_measured;
  double intercept = not_measured;
  double angle_deg = not_measured;     // atan|k|
  double angle_se_deg = not_measured;  // standard error of the fitted slope, in degrees. Neighbouring
                                       // rows see the same grains, so this understates the real spread.
  double rms_residual = not_measured;  // m, horizontal, of the window points about the line
  double base_radius = not_measured;   // m: |u| where the fitted line meets the base
  double toe_radius = not_measured;    // m: the outermost extent of the silhouette on this side
  double toe_runout = not_measured;    // m: toe_radius - base_radius (toe beyond the straight flank)
  // Quadratic h = q0 + q1 r + q2 r^2 through the window points, r = |u|. flank_curvature = q2
  // (1/m): > 0 a hollow (concave-up) flank that flattens towards the toe, < 0 a bulging
  // (convex) flank with a rounded shoulder. sagitta = q2 * (r_max - r_min)^2 / 4 (m) is how far
  // the quadratic departs from its chord at mid-window, with the same sign.
  double curvature = not_measured;
  double sagitta = not_measured;
  double apex_deficit = not_measured;  // m: height of the line at the axis minus the pile height (>= 0 rounded)
};

// What the shared silhouette path measures.
struct ProfileMeasurement {
  Silhouette silhouette;               // the pile component that was measured
  double metres_per_pixel = 0.0;       // m
  double pile_height = not_measured;   // m: the top edge of the highest pile row above the base line
  double window_low = not_measured;    // m: the fit window actually used
  double window_high = not_measured;   // m
  std::optional<FlankFit> left;
  std::optional<FlankFit> right;
  // m: height of the intersection of the two fitted flank lines minus the pile height (>= 0
  // for a rounded or truncated apex). With one side: that side's apex_deficit.
  double apex_rounding = not_measured;
};

// The shared path: measures any silhouette, rendered or from a photo. Throws tilth::Error when
// the silhouette is malformed, no pile stands on the base, the options are out of range, or a
// requested side has fewer than 3 boundary rows in the fit window (the message gives the pile
// height, window and pixel size).
[[nodiscard]] ProfileMeasurement measure_profile(const Silhouette& silhouette, const ProfileOptions& options);

// --- The 3-D surface in azimuthal sectors (simulated piles only) ---

struct SectorOptions {
  int count = 8;                     // sectors of 360/count degrees around the axis
  double azimuth_offset_deg = 0.0;   // azimuth where sector 0 begins, from +x towards +y
  double bin_width = 0.0;            // m, radial bin of the surface profile; 0 = one mean diameter
};

struct SurfacePoint {
  double r = 0.0;  // m from the axis: that of the top-most sphere of the bin
  double h = 0.0;  // m above the base: the top of that sphere
  bool in_window = false;
};

struct SectorFit {
  double azimuth_from_deg = 0.0;
  double azimuth_to_deg = 0.0;
  std::vector<SurfacePoint> profile;  // one point per non-empty radial bin, inner to outer
  bool fitted = false;                // false when fewer than 3 bins fall in the window
  std::size_t n_fit = 0;
  double slope = not_measured;        // dh/dr of h = intercept + slope * r (< 0 on a pile)
  double intercept = not_measured;    // m
  double angle_deg = not_measured;    // atan|slope|
};

struct SectorMeasurement {
  double pile_height = not_measured;  // m: the top of the highest sphere above the base
  double window_low = not_measured;   // m
  double window_high = not_measured;  // m
  std::vector<SectorFit> sectors;
  Estimate angle;  // mean and sample sd over the fitted sectors (deg); n = sectors fitted
};

// Per sector, the surface height profile h(r): radial bins, the top of the highest sphere in
// each (at that sphere's own r, so that choosing the highest sphere shifts the profile rather
// than tilting it). A line h(r) is fitted to the bins whose r lies where a first line through
// the bins in the height window is within that window; the r range is updated until it stops
// changing, so that bins are chosen by the regressor r, not by their own height.
[[nodiscard]] SectorMeasurement fit_surface_sectors(std::span<const Vec3> centres, std::span<const double> radii,
                                                    const Eigen::Vector2d& axis, double base_height,
                                                    const ProfileOptions& window, const SectorOptions& options);

// --- The pile's core ---

struct CorePacking {
  double radius = not_measured;        // m, of the central cylinder
  double height_low = not_measured;    // m above the base
  double height_high = not_measured;   // m above the base
  // Solid volume fraction in the cylinder: the exact volume of every sphere inside it (spheres
  // cut by the wall integrated in height over their circle-circle lens). sd: over `sectors`
  // equal azimuthal sectors of the cylinder; a sphere astride a sector boundary is shared
  // between the two sectors by the spherical cap beyond the boundary plane.
  Estimate solid_fraction;
  Estimate bulk_density;               // kg/m^3: solid_fraction * particle density (NaN without a density)
};

[[nodiscard]] CorePacking measure_core_packing(std::span<const Vec3> centres, std::span<const double> radii,
                                               const Eigen::Vector2d& axis, double base_height, double radius,
                                               double height_low, double height_high, double particle_density,
                                               int sectors = 8);

// --- Everything, as observables ---

struct Observable {
  std::string name;  // snake_case, as in shared/design/experiments.md
  Estimate estimate;
  std::string unit;  // "deg", "m", "1/m", "kg/m^3", "1"
};

// An observable an experiment can report: its name and unit, as its runs write them.
struct ObservableSpec {
  std::string name;
  std::string unit;
};

struct PileMeasurement {
  ProfileMeasurement profile;
  std::optional<SectorMeasurement> sectors;  // simulated piles
  std::optional<CorePacking> core;           // simulated piles

  // Side angles carry no sd (one measurement each; see FlankFit::angle_se_deg); the mean's sd
  // and those of the other two-sided values are the sample sd of left and right (n = 2).
  Estimate repose_angle;             // deg, mean of the sides measured
  Estimate repose_angle_left;        // deg
  Estimate repose_angle_right;       // deg
  Estimate repose_angle_sectors;     // deg, mean and sd over the sectors
  Estimate repose_angle_sectors_sd;  // deg, the sd above as a value of its own
  Estimate asymmetry;                // deg, left minus right
  Estimate pile_height;              // m
  Estimate pile_base_radius;         // m, where the fitted flank lines meet the base
  Estimate pile_toe_radius;          // m, outermost extent of the silhouette (the footprint)
  Estimate toe_runout;               // m, toe radius minus base radius
  Estimate flank_curvature;          // 1/m, q2 (see FlankFit::curvature)
  Estimate flank_sagitta;            // m
  Estimate apex_rounding;            // m
  Estimate core_solid_fraction;      // 1
  Estimate bulk_density;             // kg/m^3

  // The observables with a finite value, named and united as in the observable file format.
  [[nodiscard]] std::vector<Observable> observables() const;
  // Every observable observables() can give.
  [[nodiscard]] static std::vector<ObservableSpec> observable_specs();
};

// Combines the parts into the observables (the photo path passes only a profile).
[[nodiscard]] PileMeasurement summarise_pile(ProfileMeasurement profile, std::optional<SectorMeasurement> sectors,
                                             std::optional<CorePacking> core);

struct SimulatedPileOptions {
  SilhouetteView view;            // axis (x, y), base height, view azimuth, pixel size
  ProfileOptions profile;         // fit window, toe exclusion (default two mean diameters), sides
  SectorOptions sectors;
  double particle_density = not_measured;  // kg/m^3 of the solid; NaN = report no bulk density
  double core_radius_fraction = 0.5;       // of the base radius
  double core_top_fraction = 0.5;          // of the pile height; the core starts at the toe exclusion height
  // (The two add up to at most 1: on a cone the rim's top then stays under the flank.)
};

// The fit window in metres for a pile `pile_height` high: from window_low of the height (never
// below the toe exclusion height) up to window_high of it; nullopt when that band is empty. The
// one rule the measurement applies, for callers that check a configuration before measuring.
[[nodiscard]] std::optional<std::pair<double, double>> fit_window_heights(double window_low, double window_high,
                                                                          double pile_height,
                                                                          double toe_exclusion_height);

// The mean of the spheres' radii (m); `radii` must not be empty.
[[nodiscard]] double mean_radius(std::span<const double> radii);

// Whether a bulk-density core of these fractions lies inside a cone: on a cone the flank at the
// core's rim stands at (1 - radius fraction) of the height, so the top fraction may not exceed
// it (with a hair of tolerance for decimal fractions that add up to 1).
[[nodiscard]] bool core_inside_cone(double core_radius_fraction, double core_top_fraction);

// The whole operator on a simulated pile: silhouette fit, sector fit and core packing.
// Throws tilth::Error on the input errors of render_pile_silhouette and measure_profile.
[[nodiscard]] PileMeasurement measure_simulated_pile(std::span<const Vec3> centres, std::span<const double> radii,
                                                     const SimulatedPileOptions& options);

// The silhouette in light grey with the boundary points (red in the window, orange outside),
// the fitted flank lines (blue), the fit window's limits (green) and the base line and axis
// (black), for reports. `scale` >= 1 enlarges each pixel to scale x scale.
[[nodiscard]] Image profile_overlay_image(const ProfileMeasurement& profile, int scale = 1);
void save_profile_overlay_png(const ProfileMeasurement& profile, const std::filesystem::path& file, int scale = 1);

}  // namespace tilth::experiments
