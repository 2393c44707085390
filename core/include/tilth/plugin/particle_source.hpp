// SPDX-License-Identifier: MIT
#pragma once
// Particle-factory interface of the plugin ABI: something that creates spheres as a run goes on.
#include "tilth/plugin/abi.hpp"

namespace tilth::abi {

struct NewParticle {
  double position[3];  // m
  double velocity[3];  // m/s
  double radius;       // m
};

// Read-only view of the particles that exist, so a source can avoid overlaps.
struct ParticleView {
  std::size_t count;
  const double* position;  // [3 count] m
  const double* radius;    // [count] m
};

class ParticleSource {
 public:
  ParticleSource() = default;
  ParticleSource(const ParticleSource&) = delete;
  ParticleSource& operator=(const ParticleSource&) = delete;

  // Radius bounds of what the source will create (m), for the time step and the search grid.
  [[nodiscard]] virtual double min_radius() const noexcept = 0;
  [[nodiscard]] virtual double max_radius() const noexcept = 0;
  // True once the source will create nothing more.
  [[nodiscard]] virtual bool finished() const noexcept = 0;
  // Called by the core's stepping thread once per step at simulated time `time` (s). Writes up
  // to `capacity` new particles, none overlapping `existing` or each other, and returns how many.
  // Randomness must come from the seed given at creation, so a run is reproducible.
  [[nodiscard]] virtual std::size_t emit(double time, ParticleView existing, NewParticle* out,
                                         std::size_t capacity) noexcept = 0;

 protected:
  virtual ~ParticleSource() = default;
};

class ParticleSourceFactory {
 public:
  [[nodiscard]] virtual const char* name() const noexcept = 0;
  [[nodiscard]] virtual const char* description() const noexcept = 0;
  [[nodiscard]] virtual ParticleSource* create(const ParameterList& parameters, std::uint64_t seed,
                                               MessageBuffer message) const noexcept = 0;
  virtual void destroy(ParticleSource* source) const noexcept = 0;

 protected:
  ~ParticleSourceFactory() = default;
};

}  // namespace tilth::abi
