// SPDX-License-Identifier: MIT
#pragma once
// The built-in particle factory: spheres created at random in a region, at a rate, up to a
// count, without overlaps, radii fixed or drawn from a sieve table.
#include <memory>
#include <vector>

#include "tilth/plugin/particle_source.hpp"
#include "tilth/types.hpp"

namespace tilth {

// One sieve class: diameters in [d_min, d_max] (m) make up `mass_fraction` of the mass.
struct SieveClass {
  double d_min;
  double d_max;
  double mass_fraction;
};

// Draws diameters so that each class holds its share of the mass (not of the count): class k
// is picked with probability proportional to mass_fraction_k / E[d^3 | k], and the diameter is
// uniform inside the class.
class SizeDistribution {
 public:
  static SizeDistribution fixed(double radius);
  static SizeDistribution sieve(std::vector<SieveClass> classes);  // fractions are normalised
  [[nodiscard]] double min_radius() const;
  [[nodiscard]] double max_radius() const;
  // Radius (m) from two uniform numbers in [0, 1).
  [[nodiscard]] double radius(double u_class, double u_size) const;
  [[nodiscard]] const std::vector<SieveClass>& classes() const { return classes_; }

 private:
  std::vector<SieveClass> classes_;
  std::vector<double> cumulative_number_fraction_;
};

struct InsertionRegion {
  enum class Shape { box, cylinder } shape = Shape::box;
  Vec3 lower = Vec3::Zero(), upper = Vec3::Zero();  // box corners (m)
  Vec3 centre = Vec3::Zero();                       // cylinder: axis +z through centre, z from lower to upper
  double radius = 0.0;                              // m
  double z_min = 0.0, z_max = 0.0;                  // m
};

struct InsertionSettings {
  InsertionRegion region;
  SizeDistribution sizes = SizeDistribution::fixed(1e-3);
  double rate = 0.0;               // particles/s; 0 = all at once
  std::size_t count = 0;           // total to create
  double start_time = 0.0;         // s
  Vec3 velocity = Vec3::Zero();    // initial velocity (m/s)
  std::size_t attempts = 200;      // random placements tried per particle before waiting
};

// Seeded 64-bit generator (splitmix64 seeding, xoshiro256**) whose doubles are the same on
// every platform, unlike std::uniform_real_distribution's.
class Random {
 public:
  explicit Random(std::uint64_t seed);
  std::uint64_t next();
  double uniform();  // [0, 1)

 private:
  std::uint64_t state_[4];
};

std::shared_ptr<abi::ParticleSource> make_insertion(const InsertionSettings& settings, std::uint64_t seed);

}  // namespace tilth
