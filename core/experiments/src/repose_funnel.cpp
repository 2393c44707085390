// SPDX-License-Identifier: MIT
// repose-funnel (shared/design/experiments.md; the seed's Figures 6, 9, 11): spheres created in
// the upper part of a 65Mn funnel at a constant rate fall through its outlet onto a 65Mn plate
// and build a pile; once the funnel is empty and the pile at rest, the pile goes through the
// silhouette measurement operator (pile_measurement.hpp), the same code as a photo of a real pile.
//
// With base_roughness > 0 (base_roughness.hpp) the plate carries a glued layer of soil spheres
// on a disc under the pile: the base of a cone that holds the pile's spheres at a loose packing
// (0.5) with the lowest repose angle expected (20 deg), enlarged by a quarter and four mean
// sphere diameters for the toe, and never beyond the plate. A bound rather than the whole
// plate, because every glued sphere costs run time; spheres that roll beyond it meet the smooth
// plate, as they would a real plate's unprepared rim. The pile is measured from the plate
// (z = 0), without the glued spheres; its silhouette counts as standing on the base where it
// reaches down into the glued layer's height (ProfileOptions::base_contact_rows widened by it),
// and the default toe exclusion starts at the layer's top.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tilth/experiments/base_roughness.hpp"
#include "tilth/experiments/experiments.hpp"
#include "tilth/experiments/pile_measurement.hpp"
#include "tilth/experiments/silhouette.hpp"
#include "tilth/experiments/soil_model.hpp"
#include "tilth/shapes.hpp"

namespace tilth::experiments {

namespace {

constexpr double paper_particles = 24000.0;  // Section 4.3
constexpr double degree = std::numbers::pi / 180.0;
// The rough base's disc (see the top): the packing and the lowest angle that bound the pile.
constexpr double loosest_pile_packing = 0.5;
constexpr double lowest_repose_angle = 20.0 * degree;

std::vector<ParameterSpec> funnel_parameters() {
  auto specs = soil_model_parameters();
  ParameterSpec particles = integer_parameter("particles", 0, 10, 2e6, "spheres created (the pile size)");
  particles.derived_default = "round(24000 x scale)";
  particles.condition = true;
  specs.push_back(particles);
  ParameterSpec outlet = number_parameter("outlet_height", "m", 0.10, 0.0, 2.0, "height of the funnel outlet above the plate");
  outlet.minimum_exclusive = true;
  outlet.condition = true;
  specs.push_back(outlet);
  specs.push_back(number_parameter("plate_size", "m", 0.30, 0.02, 5.0, "side of the square 65Mn base plate (at z = 0)"));
  specs.push_back(number_parameter("funnel_top_diameter", "m", 0.08, 0.005, 2.0, "inner diameter of the funnel's top"));
  specs.push_back(number_parameter("funnel_outlet_diameter", "m", 0.02, 0.001, 2.0, "inner diameter of the funnel's outlet"));
  specs.push_back(number_parameter("funnel_half_angle", "deg", 30.0, 5.0, 80.0, "funnel wall angle from the vertical axis"));
  ParameterSpec rate = number_parameter("generation_rate", "1/s", 2000.0, 0.0, 1e7, "spheres created per second (Section 4.3)");
  rate.minimum_exclusive = true;
  specs.push_back(rate);
  ParameterSpec rest = number_parameter("rest_speed", "m/s", 0.01, 0.0, 10.0, "at rest: the fastest sphere slower than this");
  rest.minimum_exclusive = true;
  specs.push_back(rest);
  ParameterSpec end = number_parameter("max_time", "s", 18.0, 0.0, 1e4, "simulated time limit (Section 4.3: 18 s)");
  end.minimum_exclusive = true;
  specs.push_back(end);
  ParameterSpec check = number_parameter("check_interval", "s", 0.01, 0.0, 1.0, "simulated time between rest checks");
  check.minimum_exclusive = true;
  specs.push_back(check);
  specs.push_back(number_parameter("fit_window_low", "1", 0.10, 0.0, 1.0, "flank fit from this fraction of the pile height"));
  specs.push_back(number_parameter("fit_window_high", "1", 0.90, 0.0, 1.0, "flank fit up to this fraction of the pile height"));
  ParameterSpec toe = number_parameter("toe_exclusion_height", "m", 0.0, 0.0, 1.0, "no boundary point below this height enters a fit");
  toe.derived_default = "two mean sphere diameters";
  specs.push_back(toe);
  specs.push_back(number_parameter("view_azimuth", "deg", 0.0, -360.0, 360.0, "camera azimuth of the side view (0: looking along +y)"));
  specs.push_back(integer_parameter("sectors", 8, 3, 360, "azimuthal sectors of the 3-D surface fit"));
  ParameterSpec core_r = number_parameter("core_radius_fraction", "1", 0.5, 0.0, 1.0, "bulk-density core: radius as a fraction of the base radius");
  core_r.minimum_exclusive = true;
  specs.push_back(core_r);
  ParameterSpec core_h = number_parameter("core_top_fraction", "1", 0.5, 0.0, 1.0, "bulk-density core: top as a fraction of the pile height");
  core_h.minimum_exclusive = true;
  specs.push_back(core_h);
  for (auto& spec : base_roughness_parameters()) specs.push_back(std::move(spec));
  return specs;
}

// The funnel as the parameters give it: outlet radius, top radius, wall height.
struct Funnel {
  double outlet_radius, top_radius, height, outlet_height;
  [[nodiscard]] double radius_at(double z) const { return outlet_radius + (z - outlet_height) * (top_radius - outlet_radius) / height; }
  [[nodiscard]] double top() const { return outlet_height + height; }
};

Funnel funnel_of(const ResolvedParameters& p) {
  const double r0 = 0.5 * p.number("funnel_outlet_diameter"), r1 = 0.5 * p.number("funnel_top_diameter");
  return {r0, r1, (r1 - r0) / std::tan(p.number("funnel_half_angle") * degree), p.number("outlet_height")};
}

// Radius (m) of the glued disc under the pile (see the top of the file).
double rough_patch_radius(const ResolvedParameters& p, const SizeDistribution& sizes) {
  const double pile_volume = static_cast<double>(p.integer("particles")) * mean_sphere_volume(sizes) / loosest_pile_packing;  // m^3
  const double cone_radius = std::cbrt(3.0 * pile_volume / (std::numbers::pi * std::tan(lowest_repose_angle)));
  const double wanted = 1.25 * cone_radius + 8.0 * mean_sphere_radius(sizes);
  return std::min(wanted, 0.5 * p.number("plate_size") - p.number("base_roughness_radius"));
}

void derive_funnel(ResolvedParameters& p) {
  const std::string& e = p.experiment();
  if (!p.has_value("particles")) p.derive("particles", std::round(paper_particles * p.number("scale")), "scale");
  derive_base_roughness(p);
  const SizeDistribution sizes = particle_sizes(p);
  // Two mean diameters above what the pile stands on: the plate, or a rough base's glued layer
  // (one glued diameter high), so that a rough and a smooth base leave out the same toe.
  if (!p.has_value("toe_exclusion_height"))
    p.derive("toe_exclusion_height", base_top_height(p) + 4.0 * mean_sphere_radius(sizes),
             p.number("base_roughness") > 0.0 ? "the glued layer's height and the mean sphere diameter" : "the mean sphere diameter");
  if (!(p.number("fit_window_low") < p.number("fit_window_high")))
    throw ParameterError(fmt::format("{}: fit_window_low ({}) must be below fit_window_high ({})", e, p.number("fit_window_low"),
                                     p.number("fit_window_high")));
  const double r0 = 0.5 * p.number("funnel_outlet_diameter"), r1 = 0.5 * p.number("funnel_top_diameter");
  if (!(r1 > r0))
    throw ParameterError(fmt::format("{}: funnel_top_diameter ({} m) must exceed funnel_outlet_diameter ({} m)", e, 2 * r1, 2 * r0));
  // Spheres must pass the outlet one at a time at least; a narrower outlet is a closed funnel.
  if (!(r0 > 2.0 * sizes.max_radius()))
    throw ParameterError(fmt::format("{}: funnel_outlet_diameter ({} m) must exceed two sphere diameters ({} m)", e, 2 * r0, 4 * sizes.max_radius()));
  if (!(p.number("plate_size") > 2.0 * r1))
    throw ParameterError(fmt::format("{}: plate_size ({} m) must exceed funnel_top_diameter ({} m)", e, p.number("plate_size"), 2 * r1));
  const Funnel f = funnel_of(p);
  // The creation zone (the funnel's upper half) must hold a sphere.
  if (!(f.radius_at(f.outlet_height + 0.5 * f.height) > 2.2 * sizes.max_radius() && 0.5 * f.height > 2.2 * sizes.max_radius()))
    throw ParameterError(fmt::format("{}: the funnel ({} m high) is too small for {} m spheres", e, f.height, sizes.max_radius()));
  // The run must be able to end with the pour: the source creates its last sphere at
  // particles / generation_rate, which then falls at least from the creation zone's floor (half
  // the funnel's height) out of the funnel. A shorter run measures a pile of fewer spheres than
  // the record's particles says.
  const double rate = p.number("generation_rate");
  const double create_time = static_cast<double>(p.integer("particles")) / rate, fall_time = std::sqrt(f.height / p.number("gravity"));
  if (!(p.number("max_time") > create_time + fall_time))
    throw ParameterError(fmt::format("{}: max_time ({} s) ends the run before the pour: particles ({}) at generation_rate ({} 1/s) take {:.4g} s to "
                                     "create, and the last sphere {:.3g} s more to fall out of the funnel; raise max_time above {:.4g} s (with "
                                     "time for the pile to come to rest), or raise generation_rate",
                                     e, p.number("max_time"), p.integer("particles"), rate, create_time, fall_time, create_time + fall_time));
  // The pile is spheres below the outlet, so it is never taller than outlet_height plus a
  // sphere radius (the sector fit's height is that of the highest sphere top): a toe exclusion at
  // or above fit_window_high of that leaves every fit window empty, which the run would find out
  // only at its end.
  const double tallest = f.outlet_height + sizes.max_radius();
  if (!fit_window_heights(p.number("fit_window_low"), p.number("fit_window_high"), tallest, p.number("toe_exclusion_height")))
    throw ParameterError(fmt::format("{}: toe_exclusion_height ({} m) leaves no flank fit window: no pile below outlet_height ({} m) is taller than "
                                     "{:.4g} m, and fit_window_high ({}) of that is {:.4g} m; lower toe_exclusion_height or raise outlet_height",
                                     e, p.number("toe_exclusion_height"), f.outlet_height, tallest, p.number("fit_window_high"),
                                     p.number("fit_window_high") * tallest));
  // The bulk-density core, a cylinder of core_radius_fraction of the base radius up to
  // core_top_fraction of the height, lies inside the cone only while its rim's top does: on a
  // cone the flank at that radius stands at (1 - core_radius_fraction) of the height.
  const double core_r = p.number("core_radius_fraction"), core_h = p.number("core_top_fraction");
  if (!core_inside_cone(core_r, core_h))
    throw ParameterError(fmt::format("{}: core_radius_fraction ({}) + core_top_fraction ({}) exceed 1: the core cylinder's rim would reach above "
                                     "the pile's flank and count air as pile; keep their sum at most 1 (the defaults 0.5 and 0.5)",
                                     e, core_r, core_h));
  // A rough base's glued disc must exist and hold a sphere: its radius is bounded by the plate
  // less one glued radius, and rough_base_layout would lay none (a smooth plate in a record
  // that says rough) or refuse an empty disc at the start of the run.
  if (p.number("base_roughness") > 0.0) {
    const double glued = p.number("base_roughness_radius"), disc = rough_patch_radius(p, sizes);
    const double spheres = p.number("base_roughness") * BasePatch::disc(disc).area() / (std::numbers::pi * glued * glued);
    if (!(disc > 0.0) || std::llround(spheres) == 0)
      throw ParameterError(fmt::format("{}: the glued base has no room: its disc under the pile reaches {:.4g} m from the axis (at most "
                                       "plate_size ({} m) / 2 - base_roughness_radius ({} m)) and holds no glued sphere at base_roughness ({}); "
                                       "use a base_roughness_radius well below plate_size / 2 ({} m), or a larger plate_size",
                                       e, disc, p.number("plate_size"), glued, p.number("base_roughness"), 0.5 * p.number("plate_size")));
  }
}

ExperimentResult run_funnel(const ResolvedParameters& p, std::uint64_t seed, const RunOptions& options) {
  SoilWorld world = make_soil_world(p, options.plugins, options.threads);
  Simulation& sim = *world.simulation;
  ExperimentResult result = start_result(p, seed, world.plugins);
  const Funnel f = funnel_of(p);
  const double plate = p.number("plate_size");
  const double r_max = world.sizes.max_radius();
  // A pour is a stream falling through the skin in a few steps: twice the engine's skin (0.4 of
  // the smallest radius) rebuilds the list less often for a few more pairs tested, 1.13x per
  // step on the small funnel; a bed near rest (rod drop, slope) runs faster with the default.
  sim.settings().skin = 0.4 * world.sizes.min_radius();

  GeometryBody base;
  base.name = "base_plate";
  base.shape = make_rectangle(plate, plate);
  base.material = world.steel;
  sim.add_geometry(base);
  GluedLayer glued;
  if (p.number("base_roughness") > 0.0) {
    const auto layout = rough_base_layout(BasePatch::disc(rough_patch_radius(p, world.sizes)), p.number("base_roughness"),
                                          p.number("base_roughness_radius"), seed);
    glued = GluedLayer(sim, layout, world.soil);
    result.notes.push_back(glued.note());
  }
  GeometryBody funnel;
  funnel.name = "funnel";
  funnel.shape = make_cone(f.outlet_radius, f.top_radius, f.height);
  funnel.material = world.steel;
  funnel.position = Vec3(0.0, 0.0, f.outlet_height);
  sim.add_geometry(funnel);
  // Spheres that roll off the plate fall out of the world and are removed.
  const double half = 0.5 * plate + 0.01;
  sim.settings().domain = std::pair{Vec3(-half, -half, -0.01), Vec3(half, half, f.top() + 0.05)};

  // Created in the funnel's upper half, in the cylinder that fits inside the cone there.
  InsertionSettings insertion;
  insertion.region.shape = InsertionRegion::Shape::cylinder;
  insertion.region.centre = Vec3::Zero();
  insertion.region.z_min = f.outlet_height + 0.5 * f.height;
  insertion.region.z_max = f.top();
  insertion.region.radius = f.radius_at(insertion.region.z_min) - 1.05 * r_max;
  insertion.sizes = world.sizes;
  insertion.rate = p.number("generation_rate");
  insertion.count = static_cast<std::size_t>(p.integer("particles"));
  sim.add_source(make_insertion(insertion, seed), world.soil);

  const double max_time = p.number("max_time");
  attach_observers(sim, options, "pour", max_time, result);
  sim.initialise();
  const auto check_steps = static_cast<std::uint64_t>(std::max(1.0, std::round(p.number("check_interval") / sim.time_step())));
  const double rest_speed = p.number("rest_speed");

  // Stop when the funnel is empty and the fastest sphere is slower than rest_speed: a mean
  // energy alone is met while the stream still flows (experiments.md).
  double discharge_time = not_measured;
  std::string stop_reason;
  std::size_t in_funnel = 0;
  while (stop_reason.empty()) {
    sim.step(check_steps - sim.step_count() % check_steps);  // to the next check
    const auto& particles = sim.particles();
    in_funnel = 0;
    for (std::size_t k = 0; k < particles.size(); ++k) in_funnel += particles.position[k].z() > f.outlet_height && !is_glued(particles, k) ? 1 : 0;
    if (sim.sources_finished() && in_funnel == 0) {
      if (std::isnan(discharge_time)) discharge_time = sim.time();
      if (particles.max_speed() < rest_speed) stop_reason = "at_rest";
    }
    if (stop_reason.empty() && sim.time() + 0.5 * sim.time_step() >= max_time) stop_reason = "max_time";
  }
  note_insertion_overlaps(sim, result);
  const auto& particles = sim.particles();
  const std::size_t created = insertion.count;  // the source is finished unless max_time stopped it
  if (stop_reason == "max_time") {
    result.notes.push_back(fmt::format("stopped at max_time = {} s before the pile was at rest: {} spheres still in the funnel, fastest {:.3g} m/s{}",
                                       max_time, in_funnel, particles.max_speed(),
                                       sim.sources_finished() ? "" : "; not every sphere had been created"));
  }

  // The pile: every sphere below the outlet (a sphere left in the funnel is not pile), the
  // glued base layer left out.
  std::vector<Vec3> centres;
  std::vector<double> radii;
  for (std::size_t k = 0; k < particles.size(); ++k)
    if (!is_glued(particles, k) && particles.position[k].z() < f.outlet_height && particles.position[k].z() > -particles.radius[k]) {
      centres.push_back(particles.position[k]);
      radii.push_back(particles.radius[k]);
    }
  const std::size_t poured = free_particle_count(particles);
  if (sim.sources_finished() && poured < created)
    result.notes.push_back(fmt::format("{} of {} spheres left the plate and were removed", created - poured, created));
  if (centres.size() < 10) throw Error(fmt::format("repose-funnel: only {} spheres reached the plate; there is no pile to measure", centres.size()));

  // The sector fit takes the pile's height as its highest sphere top, and its window is empty when
  // the toe exclusion reaches fit_window_high of it: the measurement would fail then without
  // naming a key, so the same test (the same numbers) comes first, by key.
  double pile_top = 0.0;
  for (std::size_t k = 0; k < centres.size(); ++k) pile_top = std::max(pile_top, centres[k].z() + radii[k]);
  const double toe = p.number("toe_exclusion_height");
  if (!fit_window_heights(p.number("fit_window_low"), p.number("fit_window_high"), pile_top, toe))
    throw Error(fmt::format("repose-funnel: the pile of {} spheres could not be measured: it is {:.4g} m high, so its flank fit window "
                            "(fit_window_low ({}) to fit_window_high ({}) of the height, above the toe exclusion) is empty: lower "
                            "toe_exclusion_height ({} m) below {:.4g} m, or pour a taller pile (more particles)",
                            centres.size(), pile_top, p.number("fit_window_low"), p.number("fit_window_high"), toe,
                            p.number("fit_window_high") * pile_top));

  SimulatedPileOptions measure;
  measure.view.axis = Eigen::Vector2d(0.0, 0.0);
  measure.view.base_height = 0.0;
  measure.view.view_azimuth_deg = p.number("view_azimuth");
  measure.profile.window_low = p.number("fit_window_low");
  measure.profile.window_high = p.number("fit_window_high");
  measure.profile.toe_exclusion_height = p.number("toe_exclusion_height");
  if (glued.count() > 0) {
    // The pile stands on the glued layer, not on the plate: its lowest spheres rest up to a glued
    // diameter above the base line, so the band in which the pile's silhouette must touch the
    // base is widened by that height (at the default pixel size, a quarter of the smallest radius).
    double r_min = radii.front();
    for (double r : radii) r_min = std::min(r_min, r);
    measure.profile.base_contact_rows += static_cast<int>(std::ceil(2.0 * p.number("base_roughness_radius") / (0.25 * r_min)));
  }
  measure.sectors.count = static_cast<int>(p.integer("sectors"));
  measure.particle_density = p.number("soil_density");
  measure.core_radius_fraction = p.number("core_radius_fraction");
  measure.core_top_fraction = p.number("core_top_fraction");
  PileMeasurement pile;
  try {
    pile = measure_simulated_pile(centres, radii, measure);
  } catch (const Error& error) {
    throw Error(fmt::format("repose-funnel: the pile of {} spheres could not be measured: {}", centres.size(), error.what()));
  }
  result.record.observables = pile.observables();
  if (std::isfinite(discharge_time)) result.record.observables.push_back(single("discharge_time", discharge_time, "s"));
  else result.notes.push_back("the funnel never emptied: no discharge_time");
  if (pile.profile.left && pile.profile.right && std::fabs(pile.asymmetry.value) > 5.0)
    result.notes.push_back(fmt::format("left and right flanks differ by {:.1f} deg", pile.asymmetry.value));
  // A window a few grains high holds a step or two of the flank, not a slope (up to a 90 deg "angle").
  const double grain = 2.0 * mean_radius(radii);
  if (const double span = pile.profile.window_high - pile.profile.window_low; span < 2.0 * grain)
    result.notes.push_back(fmt::format("the flank fit window ({:.4g}..{:.4g} m) spans only {:.2g} mean grain diameters: the repose angle "
                                       "rests on a row or two of grains and is unreliable; pour more or smaller spheres, or lower "
                                       "toe_exclusion_height",
                                       pile.profile.window_low, pile.profile.window_high, span / grain));

  if (options.output_directory) {
    const auto silhouette_file = *options.output_directory / "silhouette.png";
    const auto fit_file = *options.output_directory / "profile_fit.png";
    save_silhouette_png(pile.profile.silhouette, silhouette_file);
    save_profile_overlay_png(pile.profile, fit_file, 1);
    result.files.push_back(silhouette_file);
    result.files.push_back(fit_file);
  }
  result.record.run = RunDescription{stop_reason, sim.time(), sim.step_count(), sim.time_step(), poured};
  return result;
}

std::vector<ObservableSpec> funnel_observables() {
  auto specs = PileMeasurement::observable_specs();
  specs.push_back({"discharge_time", "s"});
  return specs;
}

}  // namespace

const ExperimentDefinition& repose_funnel_definition() {
  static const ExperimentDefinition definition{
      "repose-funnel",
      "soil through a 65Mn funnel onto a 65Mn plate; repose angle of the pile",
      "particles = round(24000 x scale); the funnel and plate keep their size",
      funnel_parameters,
      derive_funnel,
      run_funnel,
      funnel_observables,
  };
  return definition;
}

}  // namespace tilth::experiments
