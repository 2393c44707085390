// SPDX-License-Identifier: MIT
// slope-friction (shared/design/experiments.md; the seed's Figures 4, 5 and Table 2): a small
// cohesive soil lump settles on a 65Mn plate, which then tilts at a constant rate about an axis
// through its centre (a prescribed angular velocity). Observable: the plate angle at which the
// lump's centre of mass moves down the slope, relative to the plate, faster than sliding_speed
// (1 mm/s); static friction mu = tan(angle).
//
// The lump is the largest set of spheres connected by contacts (centres closer than the sum of
// their radii plus a tenth of the smaller), so a grain that rolls off on its own does not move
// "the lump's" centre of mass.
//
// Rate dependence: once the friction limit tan(theta_s) = mu is passed, a rigid block on a plate
// tilting at omega accelerates at about g omega t / cos(theta_s), so it reaches sliding_speed v*
// after t* = sqrt(2 v* cos(theta_s) / (g omega)): the measured angle exceeds theta_s by about
// omega t* = sqrt(2 v* omega cos(theta_s) / g) (0.07 deg at 0.5 deg/s, 0.33 deg at 10 deg/s for
// mu = 0.4), plus whatever the lump creeps before it slides as a whole. The run notes give the
// first term for its rate.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "tilth/experiments/experiments.hpp"
#include "tilth/experiments/soil_model.hpp"
#include "tilth/shapes.hpp"

namespace tilth::experiments {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double degree = pi / 180.0;
constexpr double paper_lump = 200.0;        // spheres in the lump at scale 1
constexpr double paper_lump_diameter = 0.032;  // m: about two to three spheres thick for 200 spheres of 1.5 mm
constexpr double cloud_packing = 0.25;      // solid fraction of the cloud the lump is created in

ParameterSpec positive(std::string key, std::string unit, double default_value, double maximum, std::string description) {
  ParameterSpec spec = number_parameter(std::move(key), std::move(unit), default_value, 0.0, maximum, std::move(description));
  spec.minimum_exclusive = true;
  return spec;
}

std::vector<ParameterSpec> slope_parameters() {
  auto specs = soil_model_parameters();
  ParameterSpec rate = positive("tilt_rate", "deg/s", 0.5, 90.0, "tilting rate of the plate (paper: gradual; 0.5 deg/s)");
  rate.condition = true;
  specs.push_back(rate);
  ParameterSpec initial = number_parameter("initial_angle", "deg", 0.0, 0.0, 80.0, "plate angle while the lump settles, where tilting starts");
  specs.push_back(initial);
  specs.push_back(positive("max_angle", "deg", 60.0, 89.0, "give up when the plate passes this angle"));
  ParameterSpec count = integer_parameter("lump_particles", 0, 3, 1e5, "spheres in the lump");
  count.derived_default = "round(200 x scale)";
  specs.push_back(count);
  ParameterSpec diameter = positive("lump_diameter", "m", 0.0, 1.0, "diameter of the disc the lump is poured on");
  diameter.derived_default = "0.032 x sqrt(scale)";
  specs.push_back(diameter);
  specs.push_back(positive("plate_length", "m", 0.4, 5.0, "plate length along the slope (Section 2: 400 mm)"));
  specs.push_back(positive("plate_width", "m", 0.2, 5.0, "plate width across the slope (Section 2: 200 mm)"));
  specs.push_back(positive("sliding_speed", "m/s", 0.001, 1.0, "sliding: the lump's centre of mass faster than this down the slope"));
  specs.push_back(positive("settle_speed", "m/s", 0.005, 10.0, "lump settled: the fastest sphere slower than this"));
  specs.push_back(positive("max_settle_time", "s", 2.0, 100.0, "limit of the settling phase (simulated)"));
  specs.push_back(positive("check_interval", "s", 0.001, 1.0, "simulated time between sliding checks"));
  return specs;
}

void derive_slope(ResolvedParameters& p) {
  const std::string& e = p.experiment();
  if (!p.has_value("lump_particles")) p.derive("lump_particles", std::max(3.0, std::round(paper_lump * p.number("scale"))), "scale");
  if (!p.has_value("lump_diameter")) p.derive("lump_diameter", paper_lump_diameter * std::sqrt(p.number("scale")), "scale");
  if (!(p.number("initial_angle") < p.number("max_angle")))
    throw ParameterError(fmt::format("{}: initial_angle ({} deg) must be below max_angle ({} deg)", e, p.number("initial_angle"), p.number("max_angle")));
  const double d = 2.0 * particle_sizes(p).max_radius();
  if (!(p.number("lump_diameter") > 2.0 * d))
    throw ParameterError(fmt::format("{}: lump_diameter ({} m) must exceed two sphere diameters ({} m)", e, p.number("lump_diameter"), 2.0 * d));
  if (!(std::min(p.number("plate_length"), p.number("plate_width")) > 2.0 * p.number("lump_diameter")))
    throw ParameterError(fmt::format("{}: the plate ({} x {} m) must be at least twice the lump_diameter ({} m) each way", e,
                                     p.number("plate_length"), p.number("plate_width"), p.number("lump_diameter")));
}

struct Lump {
  std::size_t members = 0;
  Vec3 centre = Vec3::Zero();    // m, centre of mass
  Vec3 velocity = Vec3::Zero();  // m/s, of the centre of mass
};

// The largest contact-connected cluster (union-find over a cell grid of the largest diameter).
Lump largest_cluster(const ParticleStore& particles) {
  const std::size_t n = particles.size();
  if (n == 0) return {};
  double r_max = 0.0;
  for (double r : particles.radius) r_max = std::max(r_max, r);
  const double cell = 2.2 * r_max;
  std::vector<std::size_t> parent(n);
  for (std::size_t k = 0; k < n; ++k) parent[k] = k;
  const auto root = [&](std::size_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  const auto key = [&](long x, long y, long z) { return (static_cast<std::int64_t>(x & 0x1FFFFF) << 42) | (static_cast<std::int64_t>(y & 0x1FFFFF) << 21) | (z & 0x1FFFFF); };
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells;
  std::vector<std::array<long, 3>> index(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (int d = 0; d < 3; ++d) index[k][static_cast<std::size_t>(d)] = static_cast<long>(std::floor(particles.position[k][d] / cell));
    cells[key(index[k][0], index[k][1], index[k][2])].push_back(k);
  }
  for (std::size_t a = 0; a < n; ++a)
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto found = cells.find(key(index[a][0] + dx, index[a][1] + dy, index[a][2] + dz));
          if (found == cells.end()) continue;
          for (std::size_t b : found->second) {
            if (b <= a) continue;
            const double reach = particles.radius[a] + particles.radius[b] + 0.1 * std::min(particles.radius[a], particles.radius[b]);
            if ((particles.position[a] - particles.position[b]).squaredNorm() < reach * reach) parent[root(a)] = root(b);
          }
        }
  std::unordered_map<std::size_t, std::size_t> size;
  for (std::size_t k = 0; k < n; ++k) ++size[root(k)];
  std::size_t best = root(0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t r = root(k);
    if (size[r] > size[best] || (size[r] == size[best] && r < best)) best = r;
  }
  Lump lump;
  double mass = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (root(k) != best) continue;
    ++lump.members;
    mass += particles.mass[k];
    lump.centre += particles.mass[k] * particles.position[k];
    lump.velocity += particles.mass[k] * particles.velocity[k];
  }
  lump.centre /= mass;
  lump.velocity /= mass;
  return lump;
}

ExperimentResult run_slope(const ResolvedParameters& p, std::uint64_t seed, const RunOptions& options) {
  SoilWorld world = make_soil_world(p, options.plugins);
  Simulation& sim = *world.simulation;
  ExperimentResult result = start_result(p, seed, world.plugins);
  const double theta0 = p.number("initial_angle") * degree;
  const double length = p.number("plate_length"), width = p.number("plate_width");

  // The plate in its own frame: x across the slope (the tilt axis), y up the slope, z its normal.
  GeometryBody plate;
  plate.name = "plate";
  plate.shape = make_rectangle(width, length);
  plate.material = world.steel;
  plate.orientation = Quaternion(Eigen::AngleAxisd(theta0, Vec3::UnitX()));
  const GeometryId plate_id = sim.add_geometry(plate);
  const double reach = 0.5 * std::hypot(length, width) + 0.05;
  sim.settings().domain = std::pair{Vec3(-reach, -reach, -reach), Vec3(reach, reach, reach)};

  // The lump: poured from a loose cloud just above the plate's centre; at a tilted start the
  // cloud's base clears the plate's highest point under it.
  const double r_max = world.sizes.max_radius();
  const auto count = static_cast<std::size_t>(p.integer("lump_particles"));
  InsertionSettings cloud;
  cloud.region.shape = InsertionRegion::Shape::cylinder;
  cloud.region.centre = Vec3::Zero();
  cloud.region.radius = 0.5 * p.number("lump_diameter");
  cloud.region.z_min = cloud.region.radius * std::tan(theta0) + 0.1 * r_max;
  cloud.region.z_max = cloud.region.z_min + std::max(2.2 * r_max, static_cast<double>(count) * mean_sphere_volume(world.sizes) /
                                                                         (cloud_packing * pi * cloud.region.radius * cloud.region.radius));
  cloud.sizes = world.sizes;
  cloud.count = count;
  sim.add_source(make_insertion(cloud, seed), world.soil);
  attach_observers(sim, options, "settle and tilt", std::nullopt, result);

  StopConditions settle;
  settle.max_speed = p.number("settle_speed");
  settle.settle_after = 0.02;
  settle.end_time = p.number("max_settle_time");
  settle.check_interval = 50;
  if (sim.run(settle).stop_reason != "max_speed")
    result.notes.push_back(fmt::format("the lump was not at rest after max_settle_time = {} s (fastest sphere {:.3g} m/s)", p.number("max_settle_time"),
                                       sim.particles().max_speed()));
  if (!sim.sources_finished()) throw Error(fmt::format("slope-friction: only {} of {} lump spheres could be created", sim.particles().size(), count));
  const Lump settled = largest_cluster(sim.particles());
  if (settled.members < count / 2)
    result.notes.push_back(fmt::format("the settled lump holds only {} of {} spheres", settled.members, count));

  // Tilt: a prescribed rotation about the plate's x axis through its centre.
  const double omega = p.number("tilt_rate") * degree;
  sim.geometry()[plate_id].angular_velocity = Vec3(omega, 0.0, 0.0);
  const auto check_steps = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::round(p.number("check_interval") / sim.time_step())));
  const double max_angle = p.number("max_angle"), threshold = p.number("sliding_speed");
  double sliding_angle = not_measured;
  std::size_t members = 0;
  while (std::isnan(sliding_angle)) {
    sim.step();
    if (sim.step_count() % check_steps != 0) continue;
    const GeometryBody& body = sim.geometry()[plate_id];
    const Vec3 normal = body.direction_to_world(Vec3::UnitZ());
    const double angle = std::acos(std::clamp(normal.z(), -1.0, 1.0)) / degree;
    const Lump lump = largest_cluster(sim.particles());
    const Vec3 downslope = body.direction_to_world(-Vec3::UnitY());
    const double speed = (lump.velocity - body.surface_velocity(lump.centre)).dot(downslope);
    if (speed > threshold) {
      sliding_angle = angle;
      members = lump.members;
    } else if (angle > max_angle) {
      throw Error(fmt::format("slope-friction: the lump did not slide before the plate reached max_angle = {} deg", max_angle));
    }
  }
  if (sliding_angle < p.number("initial_angle") + 2.0 * p.number("tilt_rate") * p.number("check_interval") + 1e-9)
    result.notes.push_back(fmt::format("the lump slid as soon as tilting began at {} deg: start lower (initial_angle)", p.number("initial_angle")));
  if (members < count / 2) result.notes.push_back(fmt::format("the sliding lump held only {} of {} spheres", members, count));
  result.record.observables.push_back(single("sliding_angle", sliding_angle, "deg"));
  result.record.observables.push_back(single("static_friction", std::tan(sliding_angle * degree), "1"));
  const double g = p.number("gravity");
  result.notes.push_back(fmt::format("a rigid block at this tilt rate passes sliding_speed about {:.3f} deg after its friction limit",
                                     std::sqrt(2.0 * threshold * omega * std::cos(sliding_angle * degree) / g) / degree));
  result.record.run = RunDescription{"sliding", sim.time(), sim.step_count(), sim.time_step(), sim.particles().size()};
  return result;
}

}  // namespace

const ExperimentDefinition& slope_friction_definition() {
  static const ExperimentDefinition definition{
      "slope-friction",
      "a cohesive soil lump on a tilting 65Mn plate; the angle at which it slides",
      "lump of round(200 x scale) spheres on a disc of 32 mm x sqrt(scale)",
      slope_parameters,
      derive_slope,
      run_slope,
  };
  return definition;
}

}  // namespace tilth::experiments
