// SPDX-License-Identifier: MIT
#pragma once
// The base-roughness scene option (the `base-roughness` candidate effect of
// shared/design/gap-diagnosis.md): a layer of soil spheres glued to the steel surface the soil
// rests on, instead of a smooth plate. Free soil spheres meet the glued ones through the
// soil-soil model, so the base is rough and as cohesive as the soil.
//
// Keys (every experiment):
//   base_roughness         (1, default 0 = smooth, [0, 0.9]) areal coverage of the layer: the sum
//                          of the glued spheres' cross-sections pi r^2 over the patch area, the
//                          patch being the region their centres are spread over. 0.9 is just
//                          below the densest packing of equal discs, pi / (2 sqrt 3) = 0.9069.
//   base_roughness_radius  (m, default the mean soil sphere radius) radius of the glued spheres;
//                          refused when base_roughness is 0. A radius below the smallest soil
//                          sphere shortens the time step (the core takes the Rayleigh time of the
//                          smallest sphere in the world, glued or not).
//
// The patch is the experiment's: repose-funnel, a disc under the pile; rod-drop, the container
// floor; slope-friction, a rectangle of the plate under and downslope of the lump.
//
// Layout: a hexagonal lattice whose spacing gives the coverage, turned and shifted at random,
// each point displaced at random within half the gap between neighbours (so no two spheres
// overlap, whatever the draw), then trimmed at random to the target count
// round(coverage x area / (pi r^2)); the spacing is narrowed when the patch's edge leaves too
// few points. Random sequential adsorption would give a less regular layer, but it jams near a
// coverage of 0.547; the jittered lattice reaches 0.9 with one algorithm over the whole range,
// so a campaign's response to base_roughness has no seam. Seeded from the run's seed: the
// same seed gives the same layer.
//
// Glued spheres are soil particles with particle_fixed_translation and particle_fixed_rotation:
// the core holds their velocities at what they are set to, so on a still surface they never
// move; on a moving surface GluedLayer::follow puts them back on it after every step. Every
// measurement leaves them out (is_glued), and they do not count as the experiment's particles.
#include <cstdint>
#include <string>
#include <vector>

#include "tilth/experiments/parameters.hpp"
#include "tilth/geometry.hpp"
#include "tilth/simulation.hpp"

namespace tilth::experiments {

// The keys above, for an experiment's table.
[[nodiscard]] std::vector<ParameterSpec> base_roughness_parameters();
// Derives base_roughness_radius (the mean soil sphere radius) and refuses a radius given for a
// smooth base; throws ParameterError naming the key.
void derive_base_roughness(ResolvedParameters& parameters);

// The height (m) above the plate of what the free soil stands on: a rough base's glued layer
// top (one glued diameter, 2 base_roughness_radius), 0 on a smooth base. A measurement that
// leaves out the soil next to the base counts its margin from here, so a rough and a smooth
// base leave out the same soil.
[[nodiscard]] double base_top_height(const ResolvedParameters& parameters);

// The region of a surface, in its own frame (the surface at z = 0, +z out of it), that the
// glued spheres' centres are spread over.
struct BasePatch {
  enum class Shape { disc, rectangle };
  Shape shape = Shape::disc;
  double radius = 0.0;                                  // m, disc about the origin
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;  // m, rectangle
  [[nodiscard]] static BasePatch disc(double radius);
  [[nodiscard]] static BasePatch rectangle(double x_min, double x_max, double y_min, double y_max);
  [[nodiscard]] double area() const;  // m^2
  [[nodiscard]] bool contains(double x, double y) const;
};

struct RoughBaseLayout {
  std::vector<Vec3> centres;  // m, in the surface frame; z = radius (each sphere sits on the surface)
  double radius = 0.0;        // m
  double area = 0.0;          // m^2, of the patch
  std::size_t target = 0;     // round(coverage x area / (pi r^2))
  // Achieved areal coverage: count x pi r^2 / area.
  [[nodiscard]] double coverage() const;
};

// The layout described above. Throws Error when a sphere of `radius` does not fit the patch.
[[nodiscard]] RoughBaseLayout rough_base_layout(const BasePatch& patch, double coverage, double radius, std::uint64_t seed);

// The glued spheres of one surface in a simulation.
class GluedLayer {
 public:
  GluedLayer() = default;
  // Adds the layout's spheres to `simulation` as `material` (the soil), fixed, on `surface`
  // at its current pose (nullptr: the surface frame is the world frame).
  GluedLayer(Simulation& simulation, const RoughBaseLayout& layout, MaterialId material, const GeometryBody* surface = nullptr);
  // Sets every glued sphere's position, velocity and spin to the surface's current rigid
  // motion: after each step of a surface that moves (the tilting plate).
  void follow(Simulation& simulation, const GeometryBody& surface) const;
  [[nodiscard]] std::size_t count() const { return local_.size(); }
  // One line for the run notes: how many, how large, the coverage reached.
  [[nodiscard]] std::string note() const;

 private:
  ParticleId first_id_ = 0;  // the glued spheres' ids are first_id_ .. first_id_ + count - 1
  std::vector<Vec3> local_;  // m, centres in the surface frame
  double radius_ = 0.0;
  double area_ = 0.0;
  std::size_t target_ = 0;
};

// Whether the particle in `slot` is a glued sphere (left out of every measurement).
[[nodiscard]] inline bool is_glued(const ParticleStore& particles, std::size_t slot) {
  return (particles.flags[slot] & particle_fixed_translation) != 0;
}
// The particles that are not glued.
[[nodiscard]] std::size_t free_particle_count(const ParticleStore& particles);

}  // namespace tilth::experiments
