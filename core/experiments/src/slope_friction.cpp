// SPDX-License-Identifier: MIT
// slope-friction (shared/design/experiments.md; the seed's Figures 4, 5 and Table 2): a small
// cohesive soil lump settles on a 65Mn plate, which then tilts at a constant rate about an axis
// through its centre (a prescribed angular velocity). Observable: the plate angle at which the
// lump's centre of mass moves down the slope, relative to the plate, faster than sliding_speed
// (1 mm/s); static friction mu = tan(angle).
//
// The lump is formed the way a soil sample is placed: spheres are poured into a smooth,
// frictionless cylindrical mould standing on the level plate, settle, and the mould is taken
// away (moved out of reach); the lump settles free. Then lump and plate are turned together to
// initial_angle (a rigid rotation about the tilt axis, which saves tilting time in tests) and
// settle again before the tilt at tilt_rate begins. A compact lump matters: a lump poured
// freely onto the plate spreads into a layer one or two spheres thick, whose spheres roll down
// the slope (rolling resistance soil–65Mn 0.2 holds a single sphere only up to about 11 deg)
// long before anything slides.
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
//
// Rough plate (base_roughness > 0, base_roughness.hpp): the glued layer covers a rectangle of
// the plate, across the slope one lump diameter either side of the lump's axis and along it
// from one diameter upslope to two downslope (within the plate), so the lump sits on it and
// slides onto more of it. The spheres move rigidly with the plate: the core holds their
// velocities (particle_fixed_translation), and after every step of the tilt GluedLayer::follow
// sets their positions, velocities and spins from the plate's pose and motion. They are never
// part of the lump.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <numbers>
#include <unordered_map>
#include <unordered_set>

#include "tilth/experiments/base_roughness.hpp"
#include "tilth/experiments/experiments.hpp"
#include "tilth/experiments/soil_model.hpp"
#include "tilth/shapes.hpp"

namespace tilth::experiments {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double degree = pi / 180.0;
constexpr double paper_lump = 200.0;        // spheres in the lump at scale 1
// m: mould diameter of a lump about as high as wide (200 spheres of 1.5 mm at a packing of 0.6).
constexpr double paper_lump_diameter = 0.018;
constexpr double cloud_packing = 0.25;  // solid fraction of the cloud the lump is poured from

std::vector<ParameterSpec> slope_parameters() {
  auto specs = soil_model_parameters();
  // From 0.05 deg/s: a tilt to 60 deg then takes 1,200 s simulated, ten times the paper's rate;
  // slower, a run has no end a user would wait for.
  ParameterSpec rate = number_parameter("tilt_rate", "deg/s", 0.5, 0.05, 90.0, "tilting rate of the plate (paper: gradual; 0.5 deg/s)");
  rate.condition = true;
  specs.push_back(rate);
  ParameterSpec initial = number_parameter("initial_angle", "deg", 0.0, 0.0, 80.0, "plate angle while the lump settles, where tilting starts");
  specs.push_back(initial);
  specs.push_back(positive_parameter("max_angle", "deg", 60.0, 89.0, "give up when the plate passes this angle"));
  ParameterSpec count = integer_parameter("lump_particles", 0, 3, 1e5, "spheres in the lump");
  count.derived_default = "round(200 x scale)";
  specs.push_back(count);
  ParameterSpec diameter = positive_parameter("lump_diameter", "m", 0.0, 1.0, "inner diameter of the mould the lump is formed in");
  diameter.derived_default = "0.018 x scale^(1/3)";
  specs.push_back(diameter);
  specs.push_back(positive_parameter("plate_length", "m", 0.4, 5.0, "plate length along the slope (Section 2: 400 mm)"));
  specs.push_back(positive_parameter("plate_width", "m", 0.2, 5.0, "plate width across the slope (Section 2: 200 mm)"));
  specs.push_back(positive_parameter("sliding_speed", "m/s", 0.001, 1.0, "sliding: the lump's centre of mass faster than this down the slope"));
  specs.push_back(positive_parameter("settle_speed", "m/s", 0.005, 10.0, "lump settled: the fastest sphere slower than this"));
  specs.push_back(positive_parameter("max_settle_time", "s", 2.0, 100.0, "limit of the settling phase (simulated)"));
  specs.push_back(positive_parameter("sliding_hold", "s", 0.01, 10.0, "sliding counts once the speed stays above sliding_speed this long"));
  specs.push_back(positive_parameter("check_interval", "s", 0.001, 1.0, "simulated time between sliding checks"));
  for (auto& spec : base_roughness_parameters()) specs.push_back(std::move(spec));
  return specs;
}

void derive_slope(ResolvedParameters& p) {
  const std::string& e = p.experiment();
  if (!p.has_value("lump_particles")) p.derive("lump_particles", std::max(3.0, std::round(paper_lump * p.number("scale"))), "scale");
  if (!p.has_value("lump_diameter")) p.derive("lump_diameter", paper_lump_diameter * std::cbrt(p.number("scale")), "scale");
  derive_base_roughness(p);
  if (!(p.number("initial_angle") < p.number("max_angle")))
    throw ParameterError(fmt::format("{}: initial_angle ({} deg) must be below max_angle ({} deg)", e, p.number("initial_angle"), p.number("max_angle")));
  const double d = 2.0 * particle_sizes(p).max_radius();
  if (!(p.number("lump_diameter") > 3.0 * d))
    throw ParameterError(fmt::format("{}: lump_diameter ({} m) must exceed three sphere diameters ({} m)", e, p.number("lump_diameter"), 3.0 * d));
  if (!(std::min(p.number("plate_length"), p.number("plate_width")) > 2.0 * p.number("lump_diameter")))
    throw ParameterError(fmt::format("{}: the plate ({} x {} m) must be at least twice the lump_diameter ({} m) each way", e,
                                     p.number("plate_length"), p.number("plate_width"), p.number("lump_diameter")));
}

struct Lump {
  std::size_t members = 0;
  Vec3 centre = Vec3::Zero();    // m, centre of mass
  Vec3 velocity = Vec3::Zero();  // m/s, of the centre of mass
  double fastest = 0.0;          // m/s, the fastest member
  std::vector<bool> member;      // per particle slot
};

// The largest contact-connected cluster of free spheres (union-find over a cell grid of the
// largest diameter), as a mask over particle slots. Glued spheres are never part of it: the lump
// touches the glued layer, which would otherwise join it.
std::vector<bool> largest_cluster(const ParticleStore& particles) {
  const std::size_t n = particles.size();
  if (n == 0) return {};
  double r_max = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    if (!is_glued(particles, k)) r_max = std::max(r_max, particles.radius[k]);
  if (r_max == 0.0) return std::vector<bool>(n, false);
  const double cell = 2.2 * r_max;
  std::vector<std::size_t> parent(n);
  for (std::size_t k = 0; k < n; ++k) parent[k] = k;
  const auto root = [&](std::size_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  const auto key = [](long x, long y, long z) {
    return (static_cast<std::int64_t>(x & 0x1FFFFF) << 42) | (static_cast<std::int64_t>(y & 0x1FFFFF) << 21) | (z & 0x1FFFFF);
  };
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells;
  std::vector<std::array<long, 3>> index(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (is_glued(particles, k)) continue;
    for (std::size_t d = 0; d < 3; ++d) index[k][d] = static_cast<long>(std::floor(particles.position[k][static_cast<Eigen::Index>(d)] / cell));
    cells[key(index[k][0], index[k][1], index[k][2])].push_back(k);
  }
  for (std::size_t a = 0; a < n; ++a) {
    if (is_glued(particles, a)) continue;  // never in the cells, so never anyone's partner either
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
  }
  std::unordered_map<std::size_t, std::size_t> size;
  for (std::size_t k = 0; k < n; ++k)
    if (!is_glued(particles, k)) ++size[root(k)];
  std::size_t best = n;
  for (std::size_t k = 0; k < n; ++k) {
    if (is_glued(particles, k)) continue;
    const std::size_t r = root(k);
    if (best == n || size[r] > size[best] || (size[r] == size[best] && r < best)) best = r;
  }
  std::vector<bool> member(n, false);
  for (std::size_t k = 0; k < n; ++k) member[k] = !is_glued(particles, k) && root(k) == best;
  return member;
}

// The lump: the largest cluster, or, when `core` is given, those of its spheres whose ids are in
// `core` (the lump as it was when tilting began). Spheres joining later (a loose grain rolling
// into it) or leaving it would otherwise jolt its centre of mass.
Lump lump_of(const ParticleStore& particles, const std::unordered_set<ParticleId>* core = nullptr) {
  Lump lump;
  lump.member = largest_cluster(particles);
  double mass = 0.0;
  for (std::size_t k = 0; k < particles.size(); ++k) {
    if (lump.member[k] && core && !core->count(particles.id[k])) lump.member[k] = false;
    if (!lump.member[k]) continue;
    ++lump.members;
    mass += particles.mass[k];
    lump.centre += particles.mass[k] * particles.position[k];
    lump.velocity += particles.mass[k] * particles.velocity[k];
    lump.fastest = std::max(lump.fastest, particles.velocity[k].norm());
  }
  if (mass > 0.0) {
    lump.centre /= mass;
    lump.velocity /= mass;
  }
  return lump;
}

// Runs until the lump's fastest sphere is slower than `speed` and its centre of mass slower than
// `creep` (after `after` s), or for `limit` s; the plate is still. Loose spheres that rolled away
// do not count: on a tilted plate they roll on until they leave the world.
bool settle(Simulation& sim, double speed, double creep, double after, double limit) {
  const double start = sim.time();
  const auto check = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::round(0.001 / sim.time_step())));
  while (sim.time() - start < limit) {
    sim.step();
    if (sim.step_count() % check != 0 || sim.time() - start < after || !sim.sources_finished()) continue;
    const Lump lump = lump_of(sim.particles());
    if (lump.fastest < speed && lump.velocity.norm() < creep) return true;
  }
  return false;
}

ExperimentResult run_slope(const ResolvedParameters& p, std::uint64_t seed, const RunOptions& options) {
  SoilWorld world = make_soil_world(p, options.plugins, options.threads);
  Simulation& sim = *world.simulation;
  // The mould is smooth: it shapes the lump without carrying it.
  Material mould_material = steel_material(p);
  mould_material.name = "mould";
  const MaterialId mould_id = world.add_wall_material(mould_material, p.number("steel_restitution"), 0.0, 0.0);
  ExperimentResult result = start_result(p, seed, world.plugins);
  const double length = p.number("plate_length"), width = p.number("plate_width");
  const double settle_speed = p.number("settle_speed"), settle_limit = p.number("max_settle_time");

  // The plate in its own frame: x across the slope (the tilt axis), y up the slope, z its normal.
  GeometryBody plate;
  plate.name = "plate";
  plate.shape = make_rectangle(width, length);
  plate.material = world.steel;
  const GeometryId plate_id = sim.add_geometry(plate);
  const double reach = 0.5 * std::hypot(length, width) + 0.05;
  sim.settings().domain = std::pair{Vec3(-reach, -reach, -reach), Vec3(reach, reach, reach)};
  // The rough patch (see the top), before the lump so that its spheres are poured onto it.
  GluedLayer glued;
  if (p.number("base_roughness") > 0.0) {
    const double d = p.number("lump_diameter"), r = p.number("base_roughness_radius");
    const double across = std::min(d, 0.5 * width - r);
    const BasePatch patch = BasePatch::rectangle(-across, across, std::max(-2.0 * d, -0.5 * length + r), std::min(d, 0.5 * length - r));
    glued = GluedLayer(sim, rough_base_layout(patch, p.number("base_roughness"), r, seed), world.soil, &sim.geometry()[plate_id]);
    result.notes.push_back(glued.note());
  }

  // The lump: poured from a loose cloud into the mould on the level plate.
  const double r_max = world.sizes.max_radius();
  const auto count = static_cast<std::size_t>(p.integer("lump_particles"));
  const double mould_radius = 0.5 * p.number("lump_diameter");
  InsertionSettings cloud;
  cloud.region.shape = InsertionRegion::Shape::cylinder;
  cloud.region.centre = Vec3::Zero();
  cloud.region.radius = mould_radius - 1.05 * r_max;
  cloud.region.z_min = 0.0;
  cloud.region.z_max = std::max(2.2 * r_max, static_cast<double>(count) * mean_sphere_volume(world.sizes) /
                                                 (cloud_packing * pi * cloud.region.radius * cloud.region.radius));
  cloud.sizes = world.sizes;
  cloud.count = count;
  GeometryBody mould;
  mould.name = "mould";
  mould.shape = make_cylinder(mould_radius, cloud.region.z_max + 2.0 * r_max, false);
  mould.material = mould_id;
  const GeometryId mould_geometry = sim.add_geometry(mould);
  // The world box (reach on every side) must hold the cloud, or the core deletes the spheres
  // created above it: a tall lump (1000 spheres in the default mould: a 0.33 m cloud) would lose
  // a third. Raised only where it would cut the cloud, so every other scene keeps its box.
  if (cloud.region.z_max + 3.0 * r_max > reach) sim.settings().domain->second.z() = cloud.region.z_max + 3.0 * r_max;
  sim.add_source(make_insertion(cloud, seed), world.soil);
  attach_observers(sim, options, "lump_and_tilt", std::nullopt, result);
  // At rest: no sphere faster than settle_speed and the lump creeping at a tenth of sliding_speed.
  const double creep = 0.1 * p.number("sliding_speed");
  bool at_rest = settle(sim, settle_speed, creep, 0.02, settle_limit);
  if (!sim.sources_finished())
    throw Error(fmt::format("slope-friction: only {} of {} lump spheres could be created", free_particle_count(sim.particles()), count));
  note_insertion_overlaps(sim, result);

  // Demould: the mould leaves the world (far above it, out of every sphere's reach).
  sim.geometry()[mould_geometry].position = Vec3(0.0, 0.0, 10.0 * reach);
  at_rest = settle(sim, settle_speed, creep, 0.01, settle_limit) && at_rest;

  // Plate and lump turned together to the initial angle, at rest.
  const double theta0 = p.number("initial_angle") * degree;
  if (theta0 > 0.0) {
    const Quaternion turn(Eigen::AngleAxisd(theta0, Vec3::UnitX()));
    auto& particles = sim.particles();
    for (std::size_t k = 0; k < particles.size(); ++k) {
      particles.position[k] = turn * particles.position[k];
      particles.velocity[k].setZero();
      particles.angular_velocity[k].setZero();
    }
    sim.geometry()[plate_id].orientation = turn;
    glued.follow(sim, sim.geometry()[plate_id]);  // the same turn, exactly on the plate
    at_rest = settle(sim, settle_speed, creep, 0.01, settle_limit) && at_rest;
  }
  if (!at_rest)
    result.notes.push_back(fmt::format("the lump was not at rest after max_settle_time = {} s in some settling phase (fastest sphere now {:.3g} m/s)",
                                       settle_limit, sim.particles().max_speed()));
  const Lump settled = lump_of(sim.particles());
  // No lump left to tilt: a measurement of nothing would read as the plate's limit.
  if (settled.members == 0)
    throw Error(fmt::format("slope-friction: no lump is left on the plate after settling at initial_angle = {} deg (it slid off or fell "
                            "apart): start lower (initial_angle)",
                            p.number("initial_angle")));
  if (settled.members < count / 2)
    result.notes.push_back(fmt::format("the settled lump holds only {} of {} spheres", settled.members, count));
  std::unordered_set<ParticleId> core;
  for (std::size_t k = 0; k < sim.particles().size(); ++k)
    if (settled.member[k]) core.insert(sim.particles().id[k]);

  // Tilt: a prescribed rotation about the plate's x axis through its centre.
  const double omega = p.number("tilt_rate") * degree;
  sim.geometry()[plate_id].angular_velocity = Vec3(omega, 0.0, 0.0);
  glued.follow(sim, sim.geometry()[plate_id]);  // their velocities for the first step
  const auto check_steps = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::round(p.number("check_interval") / sim.time_step())));
  const double max_angle = p.number("max_angle"), threshold = p.number("sliding_speed");
  const double hold = p.number("sliding_hold");
  double sliding_angle = not_measured, crossed_angle = not_measured, crossed_time = 0.0;
  bool censored = false;
  std::size_t members = 0;
  double base_slip_share = 1.0;  // the base's slip over the lump's speed when it was seen to move
  // The tilt as a table, for plots of creep against angle: the lump's speed, and the mean
  // slip of its base spheres' contact points on the plate (slip near the lump's speed:
  // sliding; slip near zero while the lump moves: its base spheres roll).
  std::ofstream trace;
  if (options.output_directory) {
    const auto file = *options.output_directory / "slope_trace.csv";
    trace.open(file);
    if (!trace) throw Error(fmt::format("slope-friction: cannot write {}", file.string()));
    trace << "time_s,plate_angle_deg,lump_spheres,lump_downslope_speed_m_s,base_spheres,base_slip_speed_m_s\n";
    result.files.push_back(file);
  }
  while (std::isnan(sliding_angle)) {
    sim.step();
    glued.follow(sim, sim.geometry()[plate_id]);
    if (sim.step_count() % check_steps != 0) continue;
    const GeometryBody& body = sim.geometry()[plate_id];
    const Vec3 normal = body.direction_to_world(Vec3::UnitZ());
    const double angle = std::acos(std::clamp(normal.z(), -1.0, 1.0)) / degree;
    const Lump lump = lump_of(sim.particles(), &core);
    if (lump.members == 0)
      throw Error(fmt::format("slope-friction: the lump's spheres all left it at {:.4g} deg before its sliding was seen (check_interval "
                              "{} s too long for tilt_rate?)",
                              angle, p.number("check_interval")));
    const Vec3 downslope = body.direction_to_world(-Vec3::UnitY());
    const double speed = (lump.velocity - body.surface_velocity(lump.centre)).dot(downslope);
    // The mean downslope slip of the lump's base spheres' contact points on the plate.
    std::size_t base = 0;
    double slip = 0.0;
    {
      const auto& particles = sim.particles();
      for (std::size_t k = 0; k < particles.size(); ++k) {
        const double r = particles.radius[k];
        if (!lump.member[k] || (particles.position[k] - body.position).dot(normal) > 1.02 * r) continue;
        const Vec3 point = particles.position[k] - r * normal;
        slip += (particles.velocity[k] - r * particles.angular_velocity[k].cross(normal) - body.surface_velocity(point)).dot(downslope);
        ++base;
      }
      slip = base > 0 ? slip / static_cast<double>(base) : 0.0;
    }
    if (trace.is_open())
      trace << fmt::format("{:.6f},{:.5f},{},{:.6e},{},{:.6e}\n", sim.time(), angle, lump.members, speed, base, slip);
    // The angle where the speed first passed the threshold, once it has stayed above it for
    // `hold`: a grain knocking into the lump jolts its centre of mass for a moment only.
    if (speed > threshold) {
      if (std::isnan(crossed_angle)) crossed_angle = angle, crossed_time = sim.time();
      if (sim.time() - crossed_time >= hold - 0.5 * sim.time_step()) {
        sliding_angle = crossed_angle;
        members = lump.members;
        base_slip_share = speed > 0.0 ? slip / speed : 0.0;
      }
    } else {
      crossed_angle = not_measured;
    }
    if (std::isnan(sliding_angle) && angle > max_angle) {
      // Censored, as an operator would report it: the lump holds beyond the plate's limit.
      sliding_angle = max_angle;
      censored = true;
      members = lump.members;
      result.notes.push_back(fmt::format("the lump did not slide before the plate reached max_angle = {} deg: sliding_angle is a lower bound", max_angle));
    }
  }
  if (sliding_angle < p.number("initial_angle") + 2.0 * p.number("tilt_rate") * p.number("check_interval") + 1e-9)
    result.notes.push_back(fmt::format("the lump slid as soon as tilting began at {} deg: start lower (initial_angle)", p.number("initial_angle")));
  if (members < count / 2) result.notes.push_back(fmt::format("the sliding lump held only {} of {} spheres", members, count));
  // Sliding moves the base over the plate at about the lump's speed; a lump that rolls or shears
  // over a base that holds (high steel friction) moves with its contact points nearly at rest,
  // and tan(angle) is then not the soil-steel friction coefficient.
  if (!censored && base_slip_share < 0.5)
    result.notes.push_back(fmt::format("when the lump moved its base spheres' contact points slipped at only {:.0f} % of its speed: it "
                                       "rolled or sheared over a base that held rather than slid, so static_friction = tan(sliding_angle) "
                                       "bounds the soil-steel friction from below rather than measuring it",
                                       std::max(0.0, 100.0 * base_slip_share)));  // no "-0 %"
  result.record.observables.push_back(single("sliding_angle", sliding_angle, "deg"));
  result.record.observables.push_back(single("static_friction", std::tan(sliding_angle * degree), "1"));
  for (auto& o : result.record.observables) o.estimate.lower_bound = censored;
  const double g = p.number("gravity");
  result.notes.push_back(fmt::format("a rigid block at this tilt rate passes sliding_speed about {:.3f} deg after its friction limit",
                                     std::sqrt(2.0 * threshold * omega * std::cos(sliding_angle * degree) / g) / degree));
  result.record.run = RunDescription{censored ? "max_angle" : "sliding", sim.time(), sim.step_count(), sim.time_step(), free_particle_count(sim.particles())};
  return result;
}

std::vector<ObservableSpec> slope_observables() { return {{"sliding_angle", "deg"}, {"static_friction", "1"}}; }

}  // namespace

const ExperimentDefinition& slope_friction_definition() {
  static const ExperimentDefinition definition{
      "slope-friction",
      "a cohesive soil lump on a tilting 65Mn plate; the angle at which it slides",
      "lump of round(200 x scale) spheres formed in a mould of diameter 18 mm x scale^(1/3) (about as high as wide)",
      slope_parameters,
      derive_slope,
      run_slope,
      slope_observables,
  };
  return definition;
}

}  // namespace tilth::experiments
