// SPDX-License-Identifier: MIT
#pragma once
#include <cstddef>
#include <vector>

#include "tilth/types.hpp"

namespace tilth {

// Per-particle flags.
enum ParticleFlags : std::uint8_t {
  particle_free = 0,
  particle_fixed_rotation = 1U << 0U,     // angular velocity held at its value (rolling blocked)
  particle_fixed_translation = 1U << 1U,  // velocity held at its value
};

// Spheres in a structure-of-arrays store: each property is its own contiguous array, indexed
// by the particle's current slot. Slots change when particles are removed or re-sorted; the
// id of a particle never changes.
class ParticleStore {
 public:
  std::vector<ParticleId> id;
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s
  std::vector<Vec3> angular_velocity;  // rad/s
  std::vector<Vec3> force;             // N, of the current step
  std::vector<Vec3> torque;            // N m, of the current step
  std::vector<double> radius;          // m
  std::vector<double> mass;            // kg
  std::vector<double> inertia;         // kg m^2 (solid sphere: 2/5 m r^2)
  std::vector<MaterialId> material;
  std::vector<std::uint8_t> flags;

  [[nodiscard]] std::size_t size() const { return id.size(); }
  [[nodiscard]] bool empty() const { return id.empty(); }

  // Appends a solid sphere; returns its slot. The id is the next unused one.
  std::size_t add(const Vec3& at, double sphere_radius, double density, MaterialId material_id,
                  const Vec3& initial_velocity = Vec3::Zero());
  // Removes the particles whose `remove[slot]` is true, keeping the order of the others; throws
  // tilth::Error unless the mask has one entry per particle.
  void remove_if(const std::vector<bool>& remove);
  // Reorders slots so that new slot k holds old slot order[k]; throws tilth::Error unless
  // `order` is a permutation of the slots.
  void permute(const std::vector<std::size_t>& order);
  // Throws tilth::Error naming the first array whose length differs from the particle count
  // (the arrays are public: a push_back or pop_back on one breaks the store).
  void require_consistent() const;

  [[nodiscard]] double kinetic_energy() const;  // J, translational + rotational
  [[nodiscard]] double max_speed() const;       // m/s
  [[nodiscard]] ParticleId next_id() const { return next_id_; }

 private:
  ParticleId next_id_ = 0;
};

}  // namespace tilth
