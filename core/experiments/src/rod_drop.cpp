// SPDX-License-Identifier: MIT
// rod-drop (shared/design/experiments.md; the seed's Figures 15, 16): soil is poured into a
// cylinder, settled, struck off level at the bed depth and settled again; a 65Mn rod, axis
// vertical, falls onto the bed from drop_height. Observables: how deep its tip goes below the
// undisturbed surface, its peak deceleration, the time it takes to come to rest, and the bed's
// packing.
//
// Choices made here:
// - Strike-off: after pouring an excess and settling, every sphere whose centre lies above the
//   bed depth is removed (a straightedge at that height) and the rest settles again, so the bed
//   is as deep as asked whatever its packing. The engine cannot remove spheres from a running
//   simulation, so the struck-off bed is copied into a fresh one (tangential contact history
//   restarts; the second settling absorbs that).
// - Release (release=near_surface, the default): the rod starts with its tip just above the
//   highest sphere under it, moving down at the free-fall speed sqrt(2 g (h - clearance)) it would
//   have there after falling from drop_height h: the same impact without simulating ~0.17 s of
//   free fall over a resting bed. release=full_height simulates the fall.
// - Surface height: the mean, over square columns one mean diameter wide whose centres lie
//   within surface_radius (10 mm) of the axis, of the top of the highest sphere in each column.
// - Peak deceleration: the largest upward acceleration of the rod, (contact force / mass) - g,
//   averaged over consecutive windows of deceleration_window after the first contact (a single
//   step's force is one grain's collision, not the bed's resistance).
// - Time to rest: from the first contact until the rod's speed falls below rod_rest_speed and
//   stays there for rest_hold.
// - Rough floor (base_roughness > 0, base_roughness.hpp): the glued layer covers the container
//   floor (centres within the container radius less one glued radius), in both worlds: the
//   struck-off copy takes the free spheres only and gets the same layer anew. The layer is left
//   out of the surface, the packing and the sphere counts, and the packing's slab keeps its
//   margin from the layer's top, not from the plate.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "tilth/experiments/base_roughness.hpp"
#include "tilth/experiments/experiments.hpp"
#include "tilth/experiments/pile_measurement.hpp"
#include "tilth/experiments/soil_model.hpp"
#include "tilth/shapes.hpp"

namespace tilth::experiments {

namespace {

constexpr double pi = std::numbers::pi;
// Solid fraction the excess is poured for: above any random packing of spheres, so the bed
// always reaches the strike-off height.
constexpr double pour_packing = 0.64;
// Solid fraction of the loose cloud the spheres are created in (random placement succeeds
// easily below about 0.3).
constexpr double cloud_packing = 0.2;

std::vector<ParameterSpec> rod_parameters() {
  auto specs = soil_model_parameters();
  ParameterSpec drop = positive_parameter("drop_height", "m", 0.15, 5.0, "height of the rod's tip above the bed surface at release");
  drop.condition = true;
  specs.push_back(drop);
  ParameterSpec diameter = positive_parameter("container_diameter", "m", 0.0, 2.0, "inner diameter of the cylindrical container");
  diameter.derived_default = "0.06 x scale^(1/3)";
  specs.push_back(diameter);
  ParameterSpec depth = positive_parameter("bed_depth", "m", 0.0, 2.0, "depth of the struck-off soil bed");
  depth.derived_default = "0.05 x scale^(1/3)";
  specs.push_back(depth);
  specs.push_back(choice_parameter("container_material", "glass", {"glass", "65mn"},
                                   "container walls: glass (E 63 GPa, nu 0.23, rho 2500) or 65Mn"));
  ParameterSpec e = number_parameter("container_restitution", "1", 0.0, 0.0, 1.0, "soil-container restitution");
  e.minimum_exclusive = true;
  e.derived_default = "steel_restitution (the paper gives no soil-glass values)";
  specs.push_back(e);
  ParameterSpec mu = number_parameter("container_friction", "1", 0.0, 0.0, 5.0, "soil-container static friction");
  mu.derived_default = "steel_friction";
  specs.push_back(mu);
  ParameterSpec mu_r = number_parameter("container_rolling_friction", "1", 0.0, 0.0, 1.0, "soil-container rolling friction");
  mu_r.derived_default = "steel_rolling_friction";
  specs.push_back(mu_r);
  specs.push_back(positive_parameter("rod_diameter", "m", 0.003, 0.2, "rod diameter (Section 4.8: 3 mm)"));
  specs.push_back(positive_parameter("rod_length", "m", 0.100, 2.0, "rod length (Section 4.8: 100 mm)"));
  specs.push_back(positive_parameter("rod_density", "kg/m^3", 7865.0, 1e5, "rod density (65Mn; mass 5.56 g at the defaults)"));
  specs.push_back(choice_parameter("rod_motion", "vertical", {"vertical", "free"}, "vertical translation only, or a free 6-DOF rigid body"));
  specs.push_back(choice_parameter("release", "near_surface", {"near_surface", "full_height"},
                                   "start just above the bed at the impact speed, or simulate the whole fall"));
  specs.push_back(positive_parameter("bed_rest_speed", "m/s", 0.01, 10.0, "bed settled: the fastest sphere slower than this"));
  specs.push_back(positive_parameter("max_settle_time", "s", 3.0, 100.0, "limit of each settling phase (simulated)"));
  specs.push_back(positive_parameter("rod_rest_speed", "m/s", 0.005, 10.0, "rod at rest: slower than this ..."));
  specs.push_back(positive_parameter("rest_hold", "s", 0.01, 10.0, "... for this long"));
  specs.push_back(positive_parameter("max_drop_time", "s", 1.0, 100.0, "limit of the drop phase (simulated)"));
  specs.push_back(positive_parameter("deceleration_window", "s", 5e-4, 1.0, "averaging window of the peak deceleration"));
  specs.push_back(positive_parameter("surface_radius", "m", 0.01, 1.0, "the surface height is measured within this distance of the axis"));
  for (auto& spec : base_roughness_parameters()) specs.push_back(std::move(spec));
  return specs;
}

double cbrt_scale(const ResolvedParameters& p) { return std::cbrt(p.number("scale")); }

void derive_rod(ResolvedParameters& p) {
  const std::string& e = p.experiment();
  if (!p.has_value("container_diameter")) p.derive("container_diameter", 0.06 * cbrt_scale(p), "scale");
  if (!p.has_value("bed_depth")) p.derive("bed_depth", 0.05 * cbrt_scale(p), "scale");
  if (!p.has_value("container_restitution")) p.derive("container_restitution", p.number("steel_restitution"), "steel_restitution");
  if (!p.has_value("container_friction")) p.derive("container_friction", p.number("steel_friction"), "steel_friction");
  if (!p.has_value("container_rolling_friction"))
    p.derive("container_rolling_friction", p.number("steel_rolling_friction"), "steel_rolling_friction");
  derive_base_roughness(p);
  const SizeDistribution sizes = particle_sizes(p);
  const double d = 2.0 * sizes.max_radius();
  if (!(p.number("container_diameter") > p.number("rod_diameter") + 4.0 * d))
    throw ParameterError(fmt::format("{}: container_diameter ({} m) must exceed rod_diameter plus four sphere diameters ({} m)", e,
                                     p.number("container_diameter"), p.number("rod_diameter") + 4.0 * d));
  if (!(p.number("bed_depth") > 3.0 * d))
    throw ParameterError(fmt::format("{}: bed_depth ({} m) must be at least three sphere diameters ({} m)", e, p.number("bed_depth"), 3.0 * d));
  if (!(p.number("rod_length") >= p.number("rod_diameter")))
    throw ParameterError(fmt::format("{}: rod_length ({} m) must be at least rod_diameter ({} m)", e, p.number("rod_length"), p.number("rod_diameter")));
  // The surface is measured over columns one mean diameter wide whose centres lie within
  // surface_radius of the axis (bed_surface). The circle is fixed while the container follows
  // scale^(1/3), so check it against both: it must take in the columns around the axis (their
  // centres lie 1.41 mean radii from it; about one diameter takes in those four at least), and
  // stay inside the space the sphere centres fill, the container's radius less a sphere radius,
  // or the mean takes in the columns along the wall.
  const double surface = p.number("surface_radius"), r_mean = mean_sphere_radius(sizes);
  if (!(surface > 2.1 * r_mean))
    throw ParameterError(fmt::format("{}: surface_radius ({} m) must exceed about one mean sphere diameter (2.1 x {} m = {:.4g} m), so that the "
                                     "surface height is a mean over the columns around the axis; raise surface_radius",
                                     e, surface, r_mean, 2.1 * r_mean));
  const double inside = 0.5 * p.number("container_diameter") - sizes.max_radius();
  if (!(surface < inside))
    throw ParameterError(fmt::format("{}: surface_radius ({} m) must be below the container's radius less a sphere radius ({:.4g} m, from "
                                     "container_diameter ({} m)), or the surface height takes in the columns along the wall; lower "
                                     "surface_radius or widen the container (container_diameter or scale)",
                                     e, surface, inside, p.number("container_diameter")));
  // Released from the full height the rod falls freely for sqrt(2 h / g) before it touches the
  // bed; a drop phase shorter than that would end, after the whole settling, with no impact.
  if (p.text("release") == "full_height" && p.number("gravity") > 0.0) {
    const double fall_time = std::sqrt(2.0 * p.number("drop_height") / p.number("gravity"));
    if (!(fall_time < p.number("max_drop_time")))
      throw ParameterError(fmt::format("{}: max_drop_time ({} s) is not longer than the free fall from drop_height ({} m), {:.4g} s: the rod "
                                       "would not reach the bed; raise max_drop_time",
                                       e, p.number("max_drop_time"), p.number("drop_height"), fall_time));
  }
}

// A bed world: the soil model plus the container (and its rough floor, if asked for).
struct BedWorld {
  SoilWorld soil;
  MaterialId container = 0;
  double container_radius = 0.0;
  double container_height = 0.0;
  GluedLayer floor;
};

BedWorld make_bed_world(const ResolvedParameters& p, const RunOptions& options, double container_height, std::uint64_t seed) {
  BedWorld world{make_soil_world(p, options.plugins, options.threads), 0, 0.5 * p.number("container_diameter"), container_height, {}};
  Material wall = p.text("container_material") == "glass" ? glass_material() : steel_material(p);
  if (p.text("container_material") == "65mn") wall.name = "65mn_container";  // its own contact coefficients
  world.container = world.soil.add_wall_material(wall, p.number("container_restitution"), p.number("container_friction"),
                                                 p.number("container_rolling_friction"));
  GeometryBody cup;
  cup.name = "container";
  cup.shape = make_cylinder(world.container_radius, container_height, true);
  cup.material = world.container;
  Simulation& sim = *world.soil.simulation;
  sim.add_geometry(cup);
  if (p.number("base_roughness") > 0.0) {
    const double glued_radius = p.number("base_roughness_radius");
    const auto layout = rough_base_layout(BasePatch::disc(world.container_radius - glued_radius), p.number("base_roughness"), glued_radius, seed);
    world.floor = GluedLayer(sim, layout, world.soil.soil);
  }
  const double half = world.container_radius + 0.02;
  // Room above for the rod's fall; a sphere thrown out of the cup leaves the world.
  sim.settings().domain = std::pair{Vec3(-half, -half, -0.01), Vec3(half, half, container_height + p.number("drop_height") + p.number("rod_length") + 0.05)};
  return world;
}

// Runs until every sphere exists and the fastest is slower than `speed` (after `after` s of this
// phase), or for `limit` s. Returns whether it came to rest.
bool settle(Simulation& sim, double speed, double after, double limit) {
  StopConditions stop;
  stop.max_speed = speed;
  stop.settle_after = sim.time() + after;
  stop.end_time = sim.time() + limit;
  stop.check_interval = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::round(0.005 / sim.time_step())));
  return sim.run(stop).stop_reason == "max_speed";
}

// A closed cylinder of `facets` sides about +z, centred on the origin (the rod of a free body,
// whose reference point must be its centre of mass).
std::vector<Triangle> rod_mesh(double radius, double length, int facets) {
  std::vector<Triangle> t;
  const double h = 0.5 * length;
  for (int k = 0; k < facets; ++k) {
    const double a0 = 2.0 * pi * k / facets, a1 = 2.0 * pi * (k + 1) / facets;
    const Vec3 p0(radius * std::cos(a0), radius * std::sin(a0), 0.0), p1(radius * std::cos(a1), radius * std::sin(a1), 0.0);
    const Vec3 bottom(0, 0, -h), top(0, 0, h);
    t.push_back({p0 + bottom, p1 + bottom, p1 + top});
    t.push_back({p0 + bottom, p1 + top, p0 + top});
    t.push_back({bottom, p1 + bottom, p0 + bottom});
    t.push_back({top, p0 + top, p1 + top});
  }
  return t;
}

struct Surface {
  Estimate height;       // m, over columns
  double highest = 0.0;  // m, top of the highest sphere near the axis
};

Surface bed_surface(const ParticleStore& particles, double surface_radius, double column_width) {
  std::map<std::pair<long, long>, double> columns;
  for (std::size_t k = 0; k < particles.size(); ++k) {
    if (is_glued(particles, k)) continue;
    const Vec3& x = particles.position[k];
    const long i = static_cast<long>(std::floor(x.x() / column_width)), j = static_cast<long>(std::floor(x.y() / column_width));
    const double cx = (static_cast<double>(i) + 0.5) * column_width, cy = (static_cast<double>(j) + 0.5) * column_width;
    if (std::hypot(cx, cy) > surface_radius) continue;
    const double top = x.z() + particles.radius[k];
    auto [it, fresh] = columns.emplace(std::pair{i, j}, top);
    if (!fresh) it->second = std::max(it->second, top);
  }
  Surface s;
  if (columns.empty()) return s;
  double sum = 0.0;
  for (const auto& [key, top] : columns) sum += top, s.highest = std::max(s.highest, top);
  const double mean = sum / static_cast<double>(columns.size());
  double squares = 0.0;
  for (const auto& [key, top] : columns) squares += (top - mean) * (top - mean);
  s.height = {mean, columns.size() > 1 ? std::sqrt(squares / static_cast<double>(columns.size() - 1)) : not_measured,
              static_cast<int>(columns.size())};
  return s;
}

ExperimentResult run_rod(const ResolvedParameters& p, std::uint64_t seed, const RunOptions& options) {
  const SizeDistribution sizes = particle_sizes(p);
  const double r_max = sizes.max_radius(), r_mean = mean_sphere_radius(sizes);
  const double radius = 0.5 * p.number("container_diameter"), depth = p.number("bed_depth");
  const double rest_speed = p.number("bed_rest_speed"), settle_limit = p.number("max_settle_time");

  // --- pour an excess and settle it ---
  const double bed_volume = pi * radius * radius * depth;
  const auto pour_count = static_cast<std::size_t>(std::ceil(pour_packing * bed_volume / mean_sphere_volume(sizes)));
  InsertionSettings pour;
  pour.region.shape = InsertionRegion::Shape::cylinder;
  pour.region.centre = Vec3::Zero();
  pour.region.radius = radius - 1.05 * r_max;
  pour.region.z_min = 0.0;
  pour.region.z_max = std::max(4.0 * r_max, static_cast<double>(pour_count) * mean_sphere_volume(sizes) /
                                                (cloud_packing * pi * pour.region.radius * pour.region.radius));
  pour.sizes = sizes;
  pour.count = pour_count;  // rate 0: as fast as they fit
  const double cup_height = std::max(pour.region.z_max, depth) + 4.0 * r_max;
  BedWorld poured = make_bed_world(p, options, cup_height, seed);
  Simulation& first = *poured.soil.simulation;
  ExperimentResult result = start_result(p, seed, poured.soil.plugins);
  first.add_source(make_insertion(pour, seed), poured.soil.soil);
  attach_observers(first, options, "pour", std::nullopt, result);
  if (p.number("base_roughness") > 0.0) result.notes.push_back(poured.floor.note());
  const bool poured_at_rest = settle(first, rest_speed, 0.05, settle_limit);
  note_insertion_overlaps(first, result);
  if (!poured_at_rest)
    result.notes.push_back(fmt::format("the poured bed was not at rest after max_settle_time = {} s (fastest sphere {:.3g} m/s)",
                                       settle_limit, first.particles().max_speed()));
  if (!first.sources_finished())
    throw Error(fmt::format("rod-drop: only {} of {} spheres could be poured into the container", free_particle_count(first.particles()), pour_count));

  // --- strike off at the bed depth, settle again in a fresh world ---
  BedWorld bed = make_bed_world(p, options, cup_height, seed);
  Simulation& sim = *bed.soil.simulation;
  const auto& poured_particles = first.particles();
  double poured_top = 0.0;
  for (std::size_t k = 0; k < poured_particles.size(); ++k) {
    if (is_glued(poured_particles, k)) continue;  // the bed world has its own, the same layer
    const Vec3& x = poured_particles.position[k];
    poured_top = std::max(poured_top, x.z());
    if (x.z() <= depth && std::hypot(x.x(), x.y()) < radius) sim.add_particle(x, poured_particles.radius[k], bed.soil.soil);
  }
  if (poured_top < depth - 2.0 * r_max)
    result.notes.push_back(fmt::format("the poured bed reached only {:.4g} m, below bed_depth = {:.4g} m", poured_top + r_max, depth));

  // --- the rod, parked out of reach while the bed settles ---
  // It joins the world before the first step: the engine gathers each body's contact candidates
  // at neighbour rebuilds, and a body added after the first step had none (an out-of-range read).
  const double rod_radius = 0.5 * p.number("rod_diameter"), rod_length = p.number("rod_length");
  const double mass = p.number("rod_density") * pi * rod_radius * rod_radius * rod_length;
  const bool free = p.text("rod_motion") == "free";
  GeometryBody rod;
  rod.name = "rod";
  rod.material = bed.soil.steel;
  rod.shape = free ? make_mesh(rod_mesh(rod_radius, rod_length, 24)) : make_cylinder(rod_radius, rod_length, true, true);
  rod.position = Vec3(0.0, 0.0, 100.0 * (cup_height + rod_length));
  const GeometryId rod_id = sim.add_geometry(rod);
  const double max_drop = p.number("max_drop_time");
  attach_observers(sim, options, "drop", std::nullopt, result);
  if (!settle(sim, rest_speed, 0.01, settle_limit))
    result.notes.push_back(fmt::format("the struck-off bed was not at rest after max_settle_time = {} s", settle_limit));

  const auto& particles = sim.particles();
  const Surface surface = bed_surface(particles, p.number("surface_radius"), 2.0 * r_mean);
  if (surface.height.n == 0) throw Error("rod-drop: no sphere lies within surface_radius of the axis; the bed is empty");
  const double surface_height = surface.height.value;
  // Packing of the bed away from the walls, the floor (a rough floor's glued layer) and the
  // surface: two mean diameters off each.
  const double margin = 4.0 * r_mean;
  const double slab_low = base_top_height(p) + margin, slab_high = surface_height - margin, slab_radius = radius - margin;
  Estimate packing;
  if (slab_radius > 2.0 * r_mean && slab_high - slab_low > 2.0 * r_mean) {
    std::vector<Vec3> centres;
    std::vector<double> radii;
    for (std::size_t k = 0; k < particles.size(); ++k)
      if (!is_glued(particles, k)) centres.push_back(particles.position[k]), radii.push_back(particles.radius[k]);
    packing = measure_core_packing(centres, radii, Eigen::Vector2d(0.0, 0.0), 0.0, slab_radius, slab_low, slab_high,
                                   p.number("soil_density"), 8)
                  .solid_fraction;
    // Where the floor is rough, say where the slab starts (above the glued layer).
    if (base_top_height(p) > 0.0)
      result.notes.push_back(fmt::format("bed_packing_fraction: the bed between heights {:.4g} and {:.4g} m within {:.4g} m of the axis "
                                         "(two mean diameters off the walls, the floor's glued layer and the surface)",
                                         slab_low, slab_high, slab_radius));
  } else {
    result.notes.push_back("the bed is too small for a packing fraction away from its walls");
  }

  // --- the drop ---
  const double g = p.number("gravity"), drop_height = p.number("drop_height");
  double tip_start = surface_height + drop_height, speed_start = 0.0;
  double highest = surface_height;  // the highest sphere the rod's end can meet
  for (std::size_t k = 0; k < particles.size(); ++k)
    if (!is_glued(particles, k) && std::hypot(particles.position[k].x(), particles.position[k].y()) < rod_radius + particles.radius[k])
      highest = std::max(highest, particles.position[k].z() + particles.radius[k]);
  if (p.text("release") == "near_surface") {
    const double clearance = highest + 0.25 * r_mean - surface_height;
    if (clearance < drop_height) {
      tip_start = surface_height + clearance;
      speed_start = std::sqrt(2.0 * g * (drop_height - clearance));
    }
  }
  // drop_height is measured from the mean surface, and a grain under the rod may stand higher: a
  // tip starting below its top would start inside it, pushed out by a spurious overlap force.
  // Only the settled bed tells, so this is checked here rather than with the parameters.
  if (tip_start < highest)
    throw Error(fmt::format("rod-drop: drop_height ({} m) would start the rod's tip inside a grain: the highest sphere under the rod reaches "
                            "{:.3g} m above the mean bed surface; use a drop_height of at least that",
                            drop_height, highest - surface_height));
  {
    GeometryBody& body = sim.geometry()[rod_id];
    RigidBodyDynamics dynamics;
    dynamics.mass = mass;
    if (free) {
      body.position = Vec3(0.0, 0.0, tip_start + 0.5 * rod_length);  // the centre of mass
      const double across = mass * (3.0 * rod_radius * rod_radius + rod_length * rod_length) / 12.0;
      dynamics.principal_inertia = Vec3(across, across, 0.5 * mass * rod_radius * rod_radius);
      dynamics.free_translation = {true, true, true};
      dynamics.free_rotation = true;
    } else {
      body.position = Vec3(0.0, 0.0, tip_start);  // the tip
    }
    body.velocity = Vec3(0.0, 0.0, -speed_start);
    body.dynamics = dynamics;
  }
  const auto tip_of = [&](const GeometryBody& body) {
    return free ? Vec3(body.position - 0.5 * rod_length * body.direction_to_world(Vec3::UnitZ())) : body.position;
  };

  const double dt = sim.time_step();
  const auto window_steps = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::round(p.number("deceleration_window") / dt)));
  const double rod_rest = p.number("rod_rest_speed"), hold = p.number("rest_hold");
  const double drop_start = sim.time();
  double impact_time = not_measured, impact_speed = not_measured, quiet_since = not_measured;
  double window_sum = 0.0, peak = -std::numeric_limits<double>::infinity();
  std::uint64_t window_count = 0;
  std::string stop_reason;
  while (stop_reason.empty()) {
    const Vec3 velocity_before = sim.geometry()[rod_id].velocity;
    sim.step();
    const GeometryBody& body = sim.geometry()[rod_id];
    if (std::isnan(impact_time) && body.force.squaredNorm() > 0.0) {
      impact_time = sim.time();
      impact_speed = velocity_before.norm();
    }
    if (!std::isnan(impact_time)) {
      window_sum += body.force.z() / mass - g;
      if (++window_count == window_steps) {
        peak = std::max(peak, window_sum / static_cast<double>(window_steps));
        window_sum = 0.0;
        window_count = 0;
      }
      if (body.velocity.norm() < rod_rest) {
        if (std::isnan(quiet_since)) quiet_since = sim.time();
        if (sim.time() - quiet_since >= hold) stop_reason = "at_rest";
      } else {
        quiet_since = not_measured;
      }
    }
    if (tip_of(body).z() < 0.0) stop_reason = "rod_reached_floor";
    if (stop_reason.empty() && sim.time() - drop_start >= max_drop) stop_reason = "max_drop_time";
  }
  if (stop_reason == "rod_reached_floor")
    throw Error(fmt::format("rod-drop: the rod reached the container floor (bed depth {:.4g} m): the bed is too shallow for this drop; "
                            "use a deeper bed (scale or bed_depth) or a lower drop_height",
                            depth));
  if (std::isnan(impact_time)) throw Error(fmt::format("rod-drop: the rod never touched the bed within max_drop_time = {} s", max_drop));
  const GeometryBody& body = sim.geometry()[rod_id];
  auto& observables = result.record.observables;
  observables.push_back(single("insertion_depth", surface_height - tip_of(body).z(), "m"));
  // Still moving at the limit: the rod would have gone deeper, so the depth is a lower bound.
  if (stop_reason != "at_rest") observables.back().estimate.lower_bound = true;
  // Depth is measured from the bed's mean surface: a rod held by the grains standing above it
  // stops with its tip above that height, and the depth is negative.
  if (observables.back().estimate.value < 0.0)
    result.notes.push_back(fmt::format("the rod's tip stopped {:.3g} m above the bed's mean surface height ({:.4g} m): it did not "
                                       "penetrate the bed, and insertion_depth is negative (a bed of few or large grains has a rough "
                                       "surface; a heavier rod or a higher drop goes in)",
                                       -observables.back().estimate.value, surface_height));
  if (std::isfinite(peak)) observables.push_back(single("peak_deceleration", peak, "m/s^2"));
  if (stop_reason == "at_rest") observables.push_back(single("time_to_rest", quiet_since - impact_time, "s"));
  else
    result.notes.push_back(fmt::format("the rod was still moving ({:.3g} m/s) at max_drop_time: insertion_depth is a lower bound, and "
                                       "there is no time_to_rest",
                                       body.velocity.norm()));
  observables.push_back(single("impact_speed", impact_speed, "m/s"));
  observables.push_back(Observable{"bed_surface_height", surface.height, "m"});
  if (std::isfinite(packing.value)) observables.push_back(Observable{"bed_packing_fraction", packing, "1"});
  if (free) {
    const double tilt = std::acos(std::clamp(body.direction_to_world(Vec3::UnitZ()).z(), -1.0, 1.0)) * 180.0 / pi;
    observables.push_back(single("rod_tilt", tilt, "deg"));
  }
  result.record.run = RunDescription{stop_reason, first.time() + sim.time(), first.step_count() + sim.step_count(), dt, free_particle_count(particles)};
  return result;
}

std::vector<ObservableSpec> rod_observables() {
  return {{"insertion_depth", "m"},    {"peak_deceleration", "m/s^2"},  {"time_to_rest", "s"}, {"impact_speed", "m/s"},
          {"bed_surface_height", "m"}, {"bed_packing_fraction", "1"}, {"rod_tilt", "deg"}};
}

}  // namespace

const ExperimentDefinition& rod_drop_definition() {
  static const ExperimentDefinition definition{
      "rod-drop",
      "a 65Mn rod dropped into a soil bed in a cylinder; insertion depth",
      "container diameter (60 mm) and bed depth (50 mm) x scale^(1/3): about scale x the paper-size bed's spheres",
      rod_parameters,
      derive_rod,
      run_rod,
      rod_observables,
  };
  return definition;
}

}  // namespace tilth::experiments
