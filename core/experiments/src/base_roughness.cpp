// SPDX-License-Identifier: MIT
#include "tilth/experiments/base_roughness.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tilth/experiments/soil_model.hpp"

namespace tilth::experiments {

namespace {

constexpr double pi = std::numbers::pi;
// Densest coverage of equal discs (hexagonal packing), pi / (2 sqrt 3).
const double hexagonal_coverage = pi / (2.0 * std::sqrt(3.0));

// SplitMix64: a small generator whose output is the same on every platform and standard
// library (std::uniform_real_distribution is not), so a seed gives the same layer everywhere.
class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  double uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }  // [0, 1)

 private:
  std::uint64_t state_;
};

// The layer's own stream, apart from the insertion's use of the same run seed.
std::uint64_t layer_seed(std::uint64_t seed) { return seed ^ 0x626173655F726F75ULL; }  // "base_rou"

// Points of a hexagonal lattice of `spacing` (turned and shifted at random), each moved at
// random within a disc of half the gap (spacing - min_distance), that lie in the patch. Any two
// stay at least min_distance apart: each moved by at most (spacing - min_distance) / 2.
std::vector<Eigen::Vector2d> jittered_lattice(const BasePatch& patch, double spacing, double min_distance, std::uint64_t seed) {
  SplitMix rng(seed);
  const double turn = rng.uniform() * pi / 3.0;  // the lattice is symmetric under 60 deg
  const Eigen::Vector2d a1 = spacing * Eigen::Vector2d(std::cos(turn), std::sin(turn));
  const Eigen::Vector2d a2 = spacing * Eigen::Vector2d(std::cos(turn + pi / 3.0), std::sin(turn + pi / 3.0));
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double reach = patch.radius;  // m, the patch lies within this distance of `centre`
  if (patch.shape == BasePatch::Shape::rectangle) {
    centre = Eigen::Vector2d(0.5 * (patch.x_min + patch.x_max), 0.5 * (patch.y_min + patch.y_max));
    reach = 0.5 * std::hypot(patch.x_max - patch.x_min, patch.y_max - patch.y_min);
  }
  const Eigen::Vector2d origin = centre + rng.uniform() * a1 + rng.uniform() * a2;
  const double jitter = 0.5 * (spacing - min_distance);
  // |i a1 + j a2| >= spacing max(|i|, |j|) / sqrt(2), so this range covers the patch.
  const long m = static_cast<long>(std::ceil(1.5 * reach / spacing)) + 2;
  std::vector<Eigen::Vector2d> points;
  for (long i = -m; i <= m; ++i)
    for (long j = -m; j <= m; ++j) {
      // Drawn for every lattice point, kept or not, so the draws do not depend on the patch.
      const double r = jitter * std::sqrt(rng.uniform()), angle = 2.0 * pi * rng.uniform();
      const Eigen::Vector2d point = origin + static_cast<double>(i) * a1 + static_cast<double>(j) * a2 +
                                    r * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      if (patch.contains(point.x(), point.y())) points.push_back(point);
    }
  return points;
}

}  // namespace

std::vector<ParameterSpec> base_roughness_parameters() {
  std::vector<ParameterSpec> specs;
  specs.push_back(number_parameter("base_roughness", "1", 0.0, 0.0, 0.9,
                                   "areal coverage of a glued layer of soil spheres on the steel base (0 = smooth plate)"));
  ParameterSpec radius = positive_parameter("base_roughness_radius", "m", 0.0, 0.025, "radius of the glued spheres (base_roughness > 0)");
  radius.derived_default = "the mean soil sphere radius";
  specs.push_back(radius);
  return specs;
}

void derive_base_roughness(ResolvedParameters& p) {
  if (!(p.number("base_roughness") > 0.0) && p.given("base_roughness_radius"))
    throw ParameterError(fmt::format("{}: base_roughness_radius applies only to a rough base (base_roughness is 0); valid: "
                                     "0 < base_roughness <= 0.9, or leave base_roughness_radius out",
                                     p.experiment()));
  if (!p.has_value("base_roughness_radius"))
    p.derive("base_roughness_radius", mean_sphere_radius(particle_sizes(p)), "the mean soil sphere radius");
}

double base_top_height(const ResolvedParameters& p) {
  return p.number("base_roughness") > 0.0 ? 2.0 * p.number("base_roughness_radius") : 0.0;
}

BasePatch BasePatch::disc(double radius) {
  BasePatch patch;
  patch.shape = Shape::disc;
  patch.radius = radius;
  return patch;
}

BasePatch BasePatch::rectangle(double x_min, double x_max, double y_min, double y_max) {
  BasePatch patch;
  patch.shape = Shape::rectangle;
  patch.x_min = x_min, patch.x_max = x_max, patch.y_min = y_min, patch.y_max = y_max;
  return patch;
}

double BasePatch::area() const {
  if (shape == Shape::disc) return radius > 0.0 ? pi * radius * radius : 0.0;
  return std::max(0.0, x_max - x_min) * std::max(0.0, y_max - y_min);
}

bool BasePatch::contains(double x, double y) const {
  if (shape == Shape::disc) return x * x + y * y <= radius * radius;
  return x >= x_min && x <= x_max && y >= y_min && y <= y_max;
}

double RoughBaseLayout::coverage() const { return area > 0.0 ? static_cast<double>(centres.size()) * pi * radius * radius / area : 0.0; }

RoughBaseLayout rough_base_layout(const BasePatch& patch, double coverage, double radius, std::uint64_t seed) {
  RoughBaseLayout layout;
  layout.radius = radius;
  layout.area = patch.area();
  if (!(coverage > 0.0)) return layout;
  if (!(radius > 0.0)) throw Error(fmt::format("base roughness: the glued spheres' radius must be positive, got {} m", radius));
  if (!(layout.area > 0.0)) throw Error("base roughness: the patch for the glued spheres is empty");
  if (coverage > hexagonal_coverage)
    throw Error(fmt::format("base roughness: a coverage of {} exceeds the densest layer of equal spheres ({:.4f})", coverage, hexagonal_coverage));
  layout.target = static_cast<std::size_t>(std::llround(coverage * layout.area / (pi * radius * radius)));
  if (layout.target == 0) return layout;
  // A hair over one diameter: neighbours never overlap, even after the rotation of a tilting plate.
  const double min_distance = 2.0 * radius * (1.0 + 1e-6);
  const double density = static_cast<double>(layout.target) / layout.area;  // 1/m^2
  double spacing = std::max(min_distance, std::sqrt(2.0 / (std::sqrt(3.0) * density)));
  const std::uint64_t stream = layer_seed(seed);
  std::vector<Eigen::Vector2d> points;
  for (int attempt = 0; attempt < 40; ++attempt) {
    points = jittered_lattice(patch, spacing, min_distance, stream);
    if (points.size() >= layout.target || spacing <= min_distance) break;
    // The edge cut off more points than the lattice's density allows for: narrow it.
    const double factor = points.empty() ? 0.5 : 0.998 * std::sqrt(static_cast<double>(points.size()) / static_cast<double>(layout.target));
    spacing = std::max(min_distance, spacing * factor);
  }
  // Trimmed at random to the target count (a partial Fisher–Yates shuffle), kept in lattice order.
  std::vector<std::size_t> order(points.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  if (points.size() > layout.target) {
    SplitMix rng(stream + 1);
    for (std::size_t k = 0; k < layout.target; ++k) {
      const auto pick = k + static_cast<std::size_t>(rng.uniform() * static_cast<double>(order.size() - k));
      std::swap(order[k], order[std::min(pick, order.size() - 1)]);
    }
    order.resize(layout.target);
    std::sort(order.begin(), order.end());
  }
  for (std::size_t k : order) layout.centres.emplace_back(points[k].x(), points[k].y(), radius);
  return layout;
}

GluedLayer::GluedLayer(Simulation& simulation, const RoughBaseLayout& layout, MaterialId material, const GeometryBody* surface)
    : first_id_(simulation.particles().next_id()), local_(layout.centres), radius_(layout.radius), area_(layout.area), target_(layout.target) {
  for (std::size_t k = 0; k < local_.size(); ++k) {
    const Vec3 at = surface ? surface->to_world(local_[k]) : local_[k];
    const Vec3 velocity = surface ? surface->surface_velocity(at) : Vec3::Zero();
    const std::size_t slot = simulation.add_particle(at, radius_, material, velocity);
    auto& particles = simulation.particles();
    particles.flags[slot] = particle_fixed_translation | particle_fixed_rotation;
    particles.angular_velocity[slot] = surface ? surface->angular_velocity : Vec3::Zero();
    if (particles.id[slot] != first_id_ + k) throw Error("base roughness: internal error: the glued spheres' ids are not consecutive");
  }
}

void GluedLayer::follow(Simulation& simulation, const GeometryBody& surface) const {
  auto& particles = simulation.particles();
  for (std::size_t slot = 0; slot < particles.size(); ++slot) {
    if (!is_glued(particles, slot) || particles.id[slot] < first_id_) continue;
    const auto index = static_cast<std::size_t>(particles.id[slot] - first_id_);
    if (index >= local_.size()) continue;
    particles.position[slot] = surface.to_world(local_[index]);
    particles.velocity[slot] = surface.surface_velocity(particles.position[slot]);
    particles.angular_velocity[slot] = surface.angular_velocity;
  }
}

std::string GluedLayer::note() const {
  const double achieved = area_ > 0.0 ? static_cast<double>(local_.size()) * pi * radius_ * radius_ / area_ : 0.0;
  return fmt::format("base_roughness: {} glued spheres of radius {:.4g} m on a patch of {:.4g} m^2, coverage {:.4f} (target {} spheres)",
                     local_.size(), radius_, area_, achieved, target_);
}

std::size_t free_particle_count(const ParticleStore& particles) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < particles.size(); ++k) n += is_glued(particles, k) ? 0 : 1;
  return n;
}

}  // namespace tilth::experiments
