// SPDX-License-Identifier: MIT
#include "tilth/experiments/soil_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>

namespace tilth::experiments {

namespace {

ParameterSpec factor(std::string key, std::string symbol, double default_value, double minimum, double maximum, std::string description,
                     bool minimum_exclusive = false) {
  ParameterSpec spec = number_parameter(std::move(key), "1", default_value, minimum, maximum, std::move(description));
  spec.paper_symbol = std::move(symbol);
  spec.minimum_exclusive = minimum_exclusive;
  return spec;
}

std::string filename_of(const std::string& origin) {
  const auto slash = origin.find_last_of('/');
  return slash == std::string::npos ? origin : origin.substr(slash + 1);
}

// "d_min:d_max:fraction;..." -> classes; throws with the offending item.
std::vector<SieveClass> parse_sieve(const std::string& experiment, const std::string& text) {
  std::vector<SieveClass> classes;
  std::size_t start = 0;
  const auto fail = [&](const std::string& item, const std::string& what) {
    return ParameterError(fmt::format("{}: sieve_classes: item '{}': {}; expected 'd_min:d_max:mass_fraction;...' with diameters in m "
                                      "(0 < d_min <= d_max) and mass fractions > 0",
                                      experiment, item, what));
  };
  while (start <= text.size()) {
    const auto end = std::min(text.find(';', start), text.size());
    const std::string item = text.substr(start, end - start);
    start = end + 1;
    if (item.find_first_not_of(" \t") == std::string::npos) {
      if (end == text.size()) break;
      continue;
    }
    double v[3] = {0, 0, 0};
    std::size_t pos = 0;
    for (int k = 0; k < 3; ++k) {
      while (pos < item.size() && item[pos] == ' ') ++pos;
      const auto [stop, error] = std::from_chars(item.data() + pos, item.data() + item.size(), v[k]);
      if (error != std::errc()) throw fail(item, "not three numbers");
      pos = static_cast<std::size_t>(stop - item.data());
      while (pos < item.size() && item[pos] == ' ') ++pos;
      if (k < 2) {
        if (pos >= item.size() || item[pos] != ':') throw fail(item, "not three ':'-separated numbers");
        ++pos;
      }
    }
    if (pos != item.size()) throw fail(item, "trailing text");
    if (!(v[0] > 0.0) || !(v[1] >= v[0]) || !(v[2] > 0.0) || !std::isfinite(v[1]) || !std::isfinite(v[2])) throw fail(item, "out of range");
    if (v[1] > 0.05) throw fail(item, "a diameter above 0.05 m (did you give millimetres?)");
    classes.push_back({v[0], v[1], v[2]});
    if (end == text.size()) break;
  }
  if (classes.empty()) throw ParameterError(fmt::format("{}: size_distribution=sieve needs sieve_classes ('d_min:d_max:mass_fraction;...', m)", experiment));
  return classes;
}

// E[d^3] of a diameter uniform in [a, b].
double mean_cube(double a, double b) { return b > a ? (b * b * b * b - a * a * a * a) / (4.0 * (b - a)) : a * a * a; }
double mean_of(double a, double b) { return 0.5 * (a + b); }

// Number fractions of the classes: mass fraction / mean particle mass, normalised.
std::vector<double> number_fractions(const std::vector<SieveClass>& classes) {
  std::vector<double> n;
  double total = 0.0;
  for (const auto& c : classes) {
    n.push_back(c.mass_fraction / mean_cube(c.d_min, c.d_max));
    total += n.back();
  }
  for (double& x : n) x /= total;
  return n;
}

}  // namespace

std::vector<ParameterSpec> soil_model_parameters() {
  std::vector<ParameterSpec> specs;
  specs.push_back(positive_parameter("scale", "1", 1.0, 100.0, "size of the experiment relative to the paper's (see the experiment)"));
  specs.push_back(factor("soil_restitution", "A", 0.522, 0.0, 1.0, "soil-soil restitution coefficient", true));
  specs.push_back(factor("soil_friction", "B", 0.6, 0.0, 5.0, "soil-soil static friction coefficient"));
  specs.push_back(factor("soil_rolling_friction", "C", 0.040, 0.0, 1.0, "soil-soil rolling friction coefficient"));
  specs.push_back(factor("steel_restitution", "D", 0.5, 0.0, 1.0, "soil-65Mn restitution coefficient", true));
  specs.push_back(factor("steel_friction", "E", 0.404, 0.0, 5.0, "soil-65Mn static friction coefficient"));
  specs.push_back(factor("steel_rolling_friction", "F", 0.2, 0.0, 1.0, "soil-65Mn rolling friction coefficient"));
  ParameterSpec gamma = number_parameter("surface_energy", "J/m^2", 0.400, 0.0, 20.0, "JKR surface energy of soil (soil-soil contacts)");
  gamma.paper_symbol = std::string(1, 'G');  // not = "G": a false -Wrestrict in GCC 12 (see util.hpp)
  specs.push_back(gamma);
  specs.push_back(positive_parameter("soil_density", "kg/m^3", 2610.0, 1e5, "soil particle density (Table 3)"));
  specs.push_back(positive_parameter("soil_shear_modulus", "Pa", 1.15e7, 1e12, "soil shear modulus (Table 3)"));
  ParameterSpec nu = number_parameter("soil_poisson_ratio", "1", 0.41, 0.0, 0.5, "soil Poisson's ratio (Table 3)");
  nu.maximum_exclusive = true;
  specs.push_back(nu);
  specs.push_back(positive_parameter("steel_density", "kg/m^3", 7865.0, 1e5, "65Mn density (Table 3)"));
  specs.push_back(positive_parameter("steel_shear_modulus", "Pa", 7.9e10, 1e12, "65Mn shear modulus (Table 3)"));
  ParameterSpec nu_steel = number_parameter("steel_poisson_ratio", "1", 0.3, 0.0, 0.5, "65Mn Poisson's ratio (Table 3)");
  nu_steel.maximum_exclusive = true;
  specs.push_back(nu_steel);
  specs.push_back(number_parameter("particle_radius", "m", 1.5e-3, 1e-4, 0.02, "sphere radius (size_distribution=fixed)"));
  specs.push_back(choice_parameter("size_distribution", "fixed", {"fixed", "sieve"}, "equal spheres or a sieve table"));
  specs.push_back(text_parameter("sieve_classes", "", "size_distribution=sieve: 'd_min:d_max:mass_fraction;...' (diameters in m, by mass)"));
  ParameterSpec fraction = number_parameter("rayleigh_fraction", "1", 0.19, 0.0, 0.5, "time step as a fraction of the Rayleigh time");
  fraction.minimum_exclusive = true;
  specs.push_back(fraction);
  specs.push_back(positive_parameter("gravity", "m/s^2", 9.81, 100.0, "gravitational acceleration"));
  // Contact-model scene options (candidate effects of the gap diagnosis; soil_model.hpp).
  specs.push_back(choice_parameter("rolling_model", "constant", {"constant", "epsd"},
                                   "rolling resistance, soil-soil and soil-wall: constant torque (the paper) or elastic-plastic "
                                   "spring-dashpot"));
  specs.push_back(positive_parameter("rolling_stiffness_factor", "1", 2.25, 100.0,
                                     "rolling_model=epsd: rolling stiffness factor (k_r = factor x mu_r^2 x k_n x R*^2, Ai et al. 2011)"));
  specs.push_back(number_parameter("rolling_damping_ratio", "1", 0.3, 0.0, 10.0,
                                   "rolling_model=epsd: rolling damping ratio (of the critical damping)"));
  ParameterSpec plasticity = number_parameter("plasticity_ratio", "1", 0.0, 0.0, 1.0,
                                              "soil-soil plasticity ratio (elasto-plastic adhesive contact; 0 = elastic JKR)");
  plasticity.maximum_exclusive = true;
  specs.push_back(plasticity);
  specs.push_back(number_parameter("liquid_bridge_volume_ratio", "1", 0.0, 0.0, 0.1,
                                   "soil-soil liquid-bridge (capillary) volume ratio; 0 = dry"));
  specs.push_back(positive_parameter("liquid_surface_tension", "N/m", 0.072, 1.0,
                                     "liquid_bridge_volume_ratio > 0: surface tension of the liquid (water 0.072)"));
  ParameterSpec angle = number_parameter("liquid_contact_angle", "deg", 0.0, 0.0, 90.0,
                                         "liquid_bridge_volume_ratio > 0: contact angle of the liquid on the solid");
  angle.maximum_exclusive = true;
  specs.push_back(angle);
  specs.push_back(choice_parameter("liquid_bridges_to_walls", "no", {"no", "yes"},
                                   "liquid_bridge_volume_ratio > 0: liquid bridges soil-wall too (for a wall plugin that models them)"));
  return specs;
}

void check_soil_model(const ResolvedParameters& p) {
  if (p.text("size_distribution") == "sieve") {
    (void)parse_sieve(p.experiment(), p.text("sieve_classes"));
    if (p.given("particle_radius"))
      throw ParameterError(fmt::format("{}: particle_radius applies to size_distribution=fixed; with a sieve table the sizes come from "
                                       "sieve_classes",
                                       p.experiment()));
  } else if (!p.text("sieve_classes").empty()) {
    throw ParameterError(fmt::format("{}: sieve_classes is given but size_distribution is fixed; set size_distribution=sieve", p.experiment()));
  }
  // An option that would not reach any plugin is refused rather than ignored: a run that
  // silently drops a key would be recorded (and hashed) as a scene it is not.
  if (p.text("rolling_model") == "constant")
    for (const char* key : {"rolling_stiffness_factor", "rolling_damping_ratio"})
      if (p.given(key))
        throw ParameterError(fmt::format("{}: {} applies only with rolling_model=epsd (rolling_model is constant); set rolling_model=epsd "
                                         "or leave {} out",
                                         p.experiment(), key, key));
  if (!(p.number("liquid_bridge_volume_ratio") > 0.0))
    for (const char* key : {"liquid_surface_tension", "liquid_contact_angle", "liquid_bridges_to_walls"})
      if (p.given(key))
        throw ParameterError(fmt::format("{}: {} applies only with liquid bridges (liquid_bridge_volume_ratio is 0); valid: "
                                         "0 < liquid_bridge_volume_ratio <= 0.1, or leave {} out",
                                         p.experiment(), key, key));
}

namespace {

// The options both kinds of interaction share: the rolling model.
void add_rolling_options(const ResolvedParameters& p, std::vector<ModelOption>& options) {
  if (p.text("rolling_model") == "constant") return;
  options.emplace_back("rolling_model", p.text("rolling_model"));
  options.emplace_back("rolling_stiffness_factor", p.number("rolling_stiffness_factor"));
  options.emplace_back("rolling_damping_ratio", p.number("rolling_damping_ratio"));
}

void add_liquid_options(const ResolvedParameters& p, std::vector<ModelOption>& options) {
  if (!(p.number("liquid_bridge_volume_ratio") > 0.0)) return;
  options.emplace_back("liquid_bridge_volume_ratio", p.number("liquid_bridge_volume_ratio"));
  options.emplace_back("surface_tension", p.number("liquid_surface_tension"));                           // N/m
  options.emplace_back("liquid_contact_angle", p.number("liquid_contact_angle") * std::numbers::pi / 180.0);  // rad
}

void set_options(const std::vector<ModelOption>& options, Parameters& parameters) {
  for (const auto& [name, value] : options) {
    if (const double* number = std::get_if<double>(&value)) parameters.set(name, *number);
    else parameters.set(name, std::get<std::string>(value));
  }
}

}  // namespace

std::vector<ModelOption> soil_soil_model_options(const ResolvedParameters& p) {
  std::vector<ModelOption> options;
  add_rolling_options(p, options);
  if (p.number("plasticity_ratio") > 0.0) options.emplace_back("plasticity_ratio", p.number("plasticity_ratio"));
  add_liquid_options(p, options);
  return options;
}

std::vector<ModelOption> soil_wall_model_options(const ResolvedParameters& p) {
  std::vector<ModelOption> options;
  add_rolling_options(p, options);
  if (p.text("liquid_bridges_to_walls") == "yes") add_liquid_options(p, options);
  return options;
}

SizeDistribution particle_sizes(const ResolvedParameters& p) {
  if (p.text("size_distribution") == "sieve") return SizeDistribution::sieve(parse_sieve(p.experiment(), p.text("sieve_classes")));
  return SizeDistribution::fixed(p.number("particle_radius"));
}

double mean_sphere_volume(const SizeDistribution& sizes) {
  const auto& classes = sizes.classes();
  if (classes.empty()) return 4.0 / 3.0 * std::numbers::pi * std::pow(sizes.min_radius(), 3);
  const auto n = number_fractions(classes);
  double cube = 0.0;
  for (std::size_t k = 0; k < classes.size(); ++k) cube += n[k] * mean_cube(classes[k].d_min, classes[k].d_max);
  return std::numbers::pi / 6.0 * cube;
}

double mean_sphere_radius(const SizeDistribution& sizes) {
  const auto& classes = sizes.classes();
  if (classes.empty()) return sizes.min_radius();
  const auto n = number_fractions(classes);
  double d = 0.0;
  for (std::size_t k = 0; k < classes.size(); ++k) d += n[k] * mean_of(classes[k].d_min, classes[k].d_max);
  return 0.5 * d;
}

std::vector<std::string> inactive_scene_options(const ResolvedParameters& p) {
  std::vector<std::string> keys;
  const auto has = [&](const char* key) {
    for (const auto& spec : p.specs())
      if (spec.key == key) return true;
    return false;
  };
  if (p.text("rolling_model") == "constant") keys.insert(keys.end(), {"rolling_model", "rolling_stiffness_factor", "rolling_damping_ratio"});
  if (!(p.number("plasticity_ratio") > 0.0)) keys.emplace_back("plasticity_ratio");
  if (!(p.number("liquid_bridge_volume_ratio") > 0.0))
    keys.insert(keys.end(), {"liquid_bridge_volume_ratio", "liquid_surface_tension", "liquid_contact_angle", "liquid_bridges_to_walls"});
  if (has("base_roughness") && !(p.number("base_roughness") > 0.0)) keys.insert(keys.end(), {"base_roughness", "base_roughness_radius"});
  return keys;
}

Material soil_material(const ResolvedParameters& p) {
  return {"soil", p.number("soil_density"), p.number("soil_shear_modulus"), p.number("soil_poisson_ratio")};
}

Material steel_material(const ResolvedParameters& p) {
  return {"65mn", p.number("steel_density"), p.number("steel_shear_modulus"), p.number("steel_poisson_ratio")};
}

Material glass_material() {
  const double youngs = 63e9, poisson = 0.23;
  return {"glass", 2500.0, youngs / (2.0 * (1.0 + poisson)), poisson};
}

MaterialId SoilWorld::add_wall_material(const Material& material, double restitution, double friction, double rolling_friction,
                                        WallOptions options) {
  const MaterialId id = simulation->add_material(material);
  Parameters wall;
  wall.set("restitution", restitution).set("friction", friction).set("rolling_friction", rolling_friction);
  if (options == WallOptions::soil_model) set_options(wall_options, wall);
  interactions.push_back({"soil-" + material.name, "hertz_mindlin", wall});
  simulation->set_interaction(soil, id, "hertz_mindlin", wall);
  plugins.push_back({"soil-" + material.name, "hertz_mindlin", filename_of(simulation->plugins().origin_of_contact_model("hertz_mindlin"))});
  return id;
}

SoilWorld make_soil_world(const ResolvedParameters& p, std::shared_ptr<PluginHost> plugins, int threads) {
  SoilWorld world;
  world.simulation = std::make_unique<Simulation>(plugins ? std::move(plugins) : std::make_shared<PluginHost>());
  Simulation& sim = *world.simulation;
  world.sizes = particle_sizes(p);
  world.soil = sim.add_material(soil_material(p));
  Parameters soil;
  soil.set("restitution", p.number("soil_restitution"))
      .set("friction", p.number("soil_friction"))
      .set("rolling_friction", p.number("soil_rolling_friction"))
      .set("surface_energy", p.number("surface_energy"));
  set_options(soil_soil_model_options(p), soil);
  world.wall_options = soil_wall_model_options(p);
  world.interactions.push_back({"soil-soil", "jkr", soil});
  sim.set_interaction(world.soil, world.soil, "jkr", soil);
  world.plugins.push_back({"soil-soil", "jkr", filename_of(sim.plugins().origin_of_contact_model("jkr"))});
  const Material steel = steel_material(p);
  world.steel = world.add_wall_material(steel, p.number("steel_restitution"), p.number("steel_friction"), p.number("steel_rolling_friction"));
  sim.settings().gravity = Vec3(0.0, 0.0, -p.number("gravity"));
  sim.settings().rayleigh_fraction = p.number("rayleigh_fraction");
  sim.settings().threads = std::max(1, threads);
  sim.settings().sort_particles = true;  // pours arrive in creation order, not in space
  return world;
}

}  // namespace tilth::experiments
