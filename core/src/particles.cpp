// SPDX-License-Identifier: MIT
#include "tilth/particles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "tilth/error.hpp"

namespace tilth {

std::size_t ParticleStore::add(const Vec3& at, double sphere_radius, double density, MaterialId material_id,
                               const Vec3& initial_velocity) {
  const double sphere_mass = density * 4.0 / 3.0 * std::numbers::pi * sphere_radius * sphere_radius * sphere_radius;
  id.push_back(next_id_++);
  position.push_back(at);
  velocity.push_back(initial_velocity);
  angular_velocity.push_back(Vec3::Zero());
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(sphere_radius);
  mass.push_back(sphere_mass);
  inertia.push_back(0.4 * sphere_mass * sphere_radius * sphere_radius);
  material.push_back(material_id);
  flags.push_back(particle_free);
  return id.size() - 1;
}

namespace {
template <class T>
void keep_if(std::vector<T>& values, const std::vector<bool>& remove) {
  std::size_t out = 0;
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!remove[k]) values[out++] = values[k];
  values.resize(out);
}
template <class T>
void reorder(std::vector<T>& values, const std::vector<std::size_t>& order) {
  std::vector<T> sorted(values.size());
  for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = values[order[k]];
  values.swap(sorted);
}
}  // namespace

void ParticleStore::require_consistent() const {
  const std::size_t n = id.size();
  const std::pair<const char*, std::size_t> lengths[] = {
      {"position", position.size()}, {"velocity", velocity.size()}, {"angular_velocity", angular_velocity.size()},
      {"force", force.size()},       {"torque", torque.size()},     {"radius", radius.size()},
      {"mass", mass.size()},         {"inertia", inertia.size()},   {"material", material.size()},
      {"flags", flags.size()}};
  for (const auto& [name, length] : lengths)
    if (length != n)
      throw Error(fmt::format("the particle store's {} array holds {} values for {} particles: its arrays were changed to different "
                              "lengths (add particles with add_particle, remove them with remove_if)",
                              name, length, n));
}

void ParticleStore::remove_if(const std::vector<bool>& remove) {
  if (remove.size() != size())
    throw Error(fmt::format("remove_if: the mask has {} entries for {} particles", remove.size(), size()));
  keep_if(id, remove), keep_if(position, remove), keep_if(velocity, remove), keep_if(angular_velocity, remove);
  keep_if(force, remove), keep_if(torque, remove), keep_if(radius, remove), keep_if(mass, remove);
  keep_if(inertia, remove), keep_if(material, remove), keep_if(flags, remove);
}

void ParticleStore::permute(const std::vector<std::size_t>& order) {
  // A repeated or missing slot would copy one particle over another.
  std::vector<bool> taken(size(), false);
  bool is_permutation = order.size() == size();
  for (std::size_t k = 0; is_permutation && k < order.size(); ++k) {
    is_permutation = order[k] < size() && !taken[order[k]];
    if (is_permutation) taken[order[k]] = true;
  }
  if (!is_permutation) throw Error(fmt::format("permute: the order ({} entries) is not a permutation of the {} slots", order.size(), size()));
  reorder(id, order), reorder(position, order), reorder(velocity, order), reorder(angular_velocity, order);
  reorder(force, order), reorder(torque, order), reorder(radius, order), reorder(mass, order);
  reorder(inertia, order), reorder(material, order), reorder(flags, order);
}

double ParticleStore::kinetic_energy() const {
  double energy = 0.0;
  for (std::size_t k = 0; k < size(); ++k)
    energy += 0.5 * mass[k] * velocity[k].squaredNorm() + 0.5 * inertia[k] * angular_velocity[k].squaredNorm();
  return energy;
}

double ParticleStore::max_speed() const {
  // NaN if any speed is (std::max would skip it): a blown-up run is not at rest.
  double fastest = 0.0;
  for (const auto& v : velocity) {
    const double speed_sq = v.squaredNorm();
    if (std::isnan(speed_sq)) return speed_sq;
    fastest = std::max(fastest, speed_sq);
  }
  return std::sqrt(fastest);
}

}  // namespace tilth
