// SPDX-License-Identifier: MIT
#pragma once
// The seed paper's material model, shared by every virtual experiment: soil and 65Mn steel
// (Table 3), soil–soil contacts by Hertz–Mindlin with JKR cohesion and soil–65Mn contacts by
// Hertz–Mindlin (no slip), each with constant-torque rolling friction (Section 4.2).
//
// Parameter keys and the paper's factor letters (Table 4; defaults: the paper's optimum for
// G, C, E, A (Section 4.8) and the mid levels it held B, D, F at (Section 4.5)):
//   A soil_restitution        soil–soil restitution ("recovery") coefficient   0.522
//   B soil_friction           soil–soil static friction coefficient            0.6
//   C soil_rolling_friction   soil–soil rolling friction coefficient           0.040
//   D steel_restitution       soil–65Mn restitution coefficient                0.5
//   E steel_friction          soil–65Mn static friction coefficient            0.404
//   F steel_rolling_friction  soil–65Mn rolling friction coefficient           0.2
//   G surface_energy          JKR surface energy of soil (J/m^2)               0.400
// Table 3: soil_density 2610 kg/m^3, soil_poisson_ratio 0.41, soil_shear_modulus 1.15e7 Pa;
// steel_density 7865, steel_poisson_ratio 0.3, steel_shear_modulus 7.9e10.
// Particles: equal spheres of particle_radius (1.5 mm, Section 4.1), or with
// size_distribution=sieve a sieve table `sieve_classes` = "d_min:d_max:mass_fraction;..."
// (diameters in m, fractions by mass, normalised), drawn as tilth::SizeDistribution::sieve.
// Time step: rayleigh_fraction (0.19, Section 4.3) of the smallest sphere's Rayleigh time.
#include <memory>
#include <string>
#include <vector>

#include "tilth/experiments/observable_file.hpp"
#include "tilth/experiments/parameters.hpp"
#include "tilth/insertion.hpp"
#include "tilth/simulation.hpp"

namespace tilth::experiments {

// The keys above (with `scale`, `gravity`), for an experiment's own table to extend.
[[nodiscard]] std::vector<ParameterSpec> soil_model_parameters();

// Checks the soil-model keys beyond their ranges (a sieve table that parses, with positive
// classes); throws ParameterError naming the key.
void check_soil_model(const ResolvedParameters& parameters);

// The particle size distribution the parameters ask for.
[[nodiscard]] SizeDistribution particle_sizes(const ResolvedParameters& parameters);
// Mean sphere volume (m^3) and mean radius (m) of a size distribution, by number.
[[nodiscard]] double mean_sphere_volume(const SizeDistribution& sizes);
[[nodiscard]] double mean_sphere_radius(const SizeDistribution& sizes);

// The 65Mn and glass of the experiments (glass: E 63 GPa, nu 0.23, rho 2500; experiments.md).
[[nodiscard]] Material soil_material(const ResolvedParameters& parameters);
[[nodiscard]] Material steel_material(const ResolvedParameters& parameters);
[[nodiscard]] Material glass_material();

// A simulation with soil and 65Mn, their contact models set, gravity and the time step
// fraction from the parameters. Other wall materials are added with add_wall_material.
struct SoilWorld {
  std::unique_ptr<Simulation> simulation;
  MaterialId soil = 0;
  MaterialId steel = 0;
  SizeDistribution sizes = SizeDistribution::fixed(1.5e-3);
  std::vector<PluginUse> plugins;  // the models in use, for the observable file

  // Adds a wall material that meets soil through Hertz–Mindlin with these coefficients.
  MaterialId add_wall_material(const Material& material, double restitution, double friction, double rolling_friction);
};

// `threads`: the engine's stepping threads (results are the same for any count).
[[nodiscard]] SoilWorld make_soil_world(const ResolvedParameters& parameters, std::shared_ptr<PluginHost> plugins, int threads = 1);

}  // namespace tilth::experiments
