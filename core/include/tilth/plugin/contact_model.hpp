// SPDX-License-Identifier: MIT
#pragma once
// Contact-model interface of the plugin ABI (version in abi.hpp).
//
// Division of labour: the core detects contacts, owns the per-contact history storage,
// computes the relative kinematics at the contact point and integrates the motion; a contact
// model owns the force law. The core groups the contacts of one material pair into a batch and
// calls ContactModel::compute once for the batch, never once per contact.
#include <limits>

#include "tilth/plugin/abi.hpp"

namespace tilth::abi {

// Elastic properties of one body's material (SI).
struct MaterialProperties {
  double density;        // kg/m^3
  double shear_modulus;  // Pa
  double poisson_ratio;  // -
};

// What a model instance is created for: one unordered pair of materials, in the order the scene
// (set_interaction) names them. The one instance serves both orders, particle-particle and
// particle-wall contacts alike, and a contact does not say which body has which material: a
// model must be symmetric in material_i and material_j (the reference plugins are).
struct PairSetup {
  MaterialProperties material_i;
  MaterialProperties material_j;
  ParameterList parameters;
};

// A batch of contacts of one material pair. Vectors are interleaved xyz triples, one per
// contact. Body j of a particle-wall contact is the wall: radius_j is 0 (meaning infinite)
// and effective_radius/effective_mass are those of the particle.
struct ContactBatch {
  std::size_t count;
  double time_step;  // s
  // inputs
  const double* overlap;             // [count] m, ri + rj - distance; negative across a gap
  const double* normal;              // [3 count] unit, from body j towards body i
  const double* relative_velocity;   // [3 count] m/s, velocity of i minus j at the contact point
  const double* angular_velocity_i;  // [3 count] rad/s
  const double* angular_velocity_j;  // [3 count] rad/s (a wall's own angular velocity)
  const double* radius_i;            // [count] m
  const double* radius_j;            // [count] m, 0 for a wall
  const double* effective_radius;    // [count] m, R*
  const double* effective_mass;      // [count] kg, m*
  double* history;                   // [count * history_stride] the model's slots, all zero at first touch
  std::size_t history_stride;        // doubles per contact, >= the model's history_slots()
  // outputs, written (not added) by the model for every contact of the batch
  double* force;     // [3 count] N, on body i; body j receives the opposite
  double* torque_i;  // [3 count] N m, on i, besides the moment of `force` about i's centre
  double* torque_j;  // [3 count] N m, on j, besides the moment of -force about j's centre
};

// A force law for one material pair. Created by its factory, destroyed by the same factory.
class ContactModel {
 public:
  ContactModel() = default;
  ContactModel(const ContactModel&) = delete;
  ContactModel& operator=(const ContactModel&) = delete;

  // Number of doubles of per-contact history the model keeps. Called once after creation.
  // Default: none.
  [[nodiscard]] virtual std::size_t history_slots() const noexcept { return 0; }

  // Largest separation beyond touching (m, >= 0) at which the model still exerts a force, for a
  // contact of effective radius R* up to the one given. The core searches that far. Called at
  // initialisation, and again at a neighbour-list rebuild that finds a sphere larger than any
  // before, with the largest sphere radius (the largest R* any contact can have: a sphere
  // against a wall has R* = R). Default: 0 (touching only).
  [[nodiscard]] virtual double interaction_range(double effective_radius) const noexcept {
    (void)effective_radius;
    return 0.0;
  }

  // Largest stable time step (s) this model allows for a particle of the given radius and mass;
  // the core takes the minimum of this and its Rayleigh-time rule. Default: no limit.
  [[nodiscard]] virtual double critical_time_step(double radius, double mass) const noexcept {
    (void)radius;
    (void)mass;
    return std::numeric_limits<double>::infinity();
  }

  // Computes forces and torques of every contact of the batch, updating history in place.
  // Called once per step per batch, possibly from several threads at once on disjoint batches:
  // it must not modify the model itself. It cannot fail; a model clamps or saturates instead.
  virtual void compute(const ContactBatch& batch) const noexcept = 0;

 protected:
  virtual ~ContactModel() = default;  // destroyed only by its factory
};

// Registered by a plugin; lives as long as the plugin stays loaded (a static object).
class ContactModelFactory {
 public:
  [[nodiscard]] virtual const char* name() const noexcept = 0;         // e.g. "hertz_mindlin"
  [[nodiscard]] virtual const char* description() const noexcept = 0;  // one line, for listings
  // Creates a model for a material pair, or returns nullptr and writes why into `message`.
  // Called by the core's set-up thread only.
  [[nodiscard]] virtual ContactModel* create(const PairSetup& setup, MessageBuffer message) const noexcept = 0;
  // Destroys a model this factory created. Called by the core when the last user lets go.
  virtual void destroy(ContactModel* model) const noexcept = 0;

 protected:
  ~ContactModelFactory() = default;
};

}  // namespace tilth::abi
