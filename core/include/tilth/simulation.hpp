// SPDX-License-Identifier: MIT
#pragma once
// A world of spheres, geometry and contact models, advanced by velocity Verlet.
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tilth/geometry.hpp"
#include "tilth/materials.hpp"
#include "tilth/neighbour_list.hpp"
#include "tilth/particles.hpp"
#include "tilth/plugin_host.hpp"

namespace tilth {

class Simulation;

// Something that watches a run: output writers, probes, progress. Called on the stepping thread.
class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_start(const Simulation& simulation) { (void)simulation; }
  virtual void on_step(const Simulation& simulation) { (void)simulation; }  // after every step
  virtual void on_finish(const Simulation& simulation) { (void)simulation; }
};

struct SimulationSettings {
  Vec3 gravity{0.0, 0.0, -9.81};              // m/s^2
  std::optional<double> time_step;            // s; when unset, rayleigh_fraction of the Rayleigh time
  double rayleigh_fraction = 0.19;
  double skin = 0.0;                          // m; 0 = a tenth of the smallest particle diameter
  // Particles whose centre leaves this box are removed (when set).
  std::optional<std::pair<Vec3, Vec3>> domain;
  // Threads the step uses (OpenMP), never more. Results are the same bit for bit for any count.
  int threads = 1;
  // At every neighbour-list rebuild, reorder the particles' slots along the cell grid so that
  // partners lie near each other in memory: faster where particles arrive or mix (a pour), but
  // slots change (ids do not; find a particle by ParticleStore::id). Off: slots keep their order.
  bool sort_particles = false;
};

// When a run stops. A condition that is not set does not apply; the run stops at the first
// condition met (checked every `check_interval` steps).
struct StopConditions {
  std::optional<double> end_time;                        // s
  std::optional<std::uint64_t> max_steps;
  std::optional<double> kinetic_energy_per_particle;     // J: stop when the mean falls below
  std::optional<double> max_speed;                       // m/s: stop when the fastest is slower
  double settle_after = 0.0;  // s: energy and speed criteria apply only after this time
  std::uint64_t check_interval = 100;
};

// Particles that sources created overlapping a geometry body by more than a tenth of their
// radius: an insertion region that reaches into a wall. Such a sphere is pushed out at speed.
struct InsertionOverlaps {
  std::uint64_t particles = 0;
  std::string first;  // "particle ID (radius R m) at (x, y, z) m, d m into 'body'"; empty when none
  // "N particles were created overlapping geometry by more than a tenth of their radius (the
  // first: ...)", for a warning or a note; empty when none.
  [[nodiscard]] std::string summary() const;
};

struct RunResult {
  std::string stop_reason;  // "end_time", "max_steps", "kinetic_energy", "max_speed"
  std::uint64_t steps = 0;
  double simulated_time = 0.0;  // s, of this run
  double wall_seconds = 0.0;
  double particle_steps_per_second = 0.0;
};

class Simulation {
 public:
  explicit Simulation(std::shared_ptr<PluginHost> host = std::make_shared<PluginHost>());
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  PluginHost& plugins() { return *host_; }
  SimulationSettings& settings() { return settings_; }
  [[nodiscard]] const SimulationSettings& settings() const { return settings_; }

  MaterialId add_material(const Material& material);
  [[nodiscard]] const std::vector<Material>& materials() const { return materials_; }
  [[nodiscard]] MaterialId material_id(const std::string& name) const;  // throws when unknown

  // The contact model and parameters for contacts between materials a and b (either order).
  void set_interaction(MaterialId a, MaterialId b, const std::string& model, const Parameters& parameters);

  GeometryId add_geometry(GeometryBody body);
  // Poses and motions may be changed between steps (a tool driven by the caller or an observer).
  // A material without a model for every particle material, or a missing shape, is refused at
  // the next step() or run() call, or after the observers that changed it.
  [[nodiscard]] std::vector<GeometryBody>& geometry() { return geometry_; }
  [[nodiscard]] const std::vector<GeometryBody>& geometry() const { return geometry_; }
  [[nodiscard]] GeometryId geometry_id(const std::string& name) const;

  void add_source(std::shared_ptr<abi::ParticleSource> source, MaterialId material);
  [[nodiscard]] bool sources_finished() const;
  // What the sources created inside geometry so far (the sources do not see the bodies).
  [[nodiscard]] const InsertionOverlaps& insertion_overlaps() const;
  std::size_t add_particle(const Vec3& position, double radius, MaterialId material, const Vec3& velocity = Vec3::Zero());

  void add_observer(std::shared_ptr<Observer> observer);

  // Fixes the time step and checks that every material pair in use has a model. Called by the
  // first step; call it earlier to read time_step().
  void initialise();
  void step();
  // Advances `count` steps, the observers called after each, in one parallel region: cheaper
  // than `count` calls of step() on several threads, and the same bit for bit.
  void step(std::uint64_t count);
  RunResult run(const StopConditions& stop);

  // Positions, velocities and flags may be changed between steps; add particles with
  // add_particle. Radii and materials are read by every step's forces and by the contact search:
  // a radius below the smallest the time step was sized for, or a material absent at set-up, is
  // refused at the next step() or run() call (or, changed by an observer, at the next rebuild).
  // A radius changed between step() or run() calls is searched with at the next step; one an
  // observer changes, at the next rebuild. The arrays must keep one length (remove_if, permute).
  // After step() or run() throws, the simulation is half-way through a step: do not step it on.
  [[nodiscard]] ParticleStore& particles() { return particles_; }
  [[nodiscard]] const ParticleStore& particles() const { return particles_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::uint64_t step_count() const { return steps_; }
  [[nodiscard]] double time_step() const { return time_step_; }
  // The longest step (s) a sphere of `material` and `radius` (m) allows, as initialise() sizes
  // the step: the Rayleigh fraction (unless time_step is fixed) and each model's critical step.
  // A particle added after set-up joins where time_step() is no longer than this. Throws for a
  // material id out of range or a radius not positive and finite.
  [[nodiscard]] double time_step_needed(MaterialId material, double radius) const;
  // The Rayleigh time (s) of the smallest sphere set up for (after initialise()): a fixed
  // time_step above it is beyond explicit DEM's stability, and callers should say so.
  [[nodiscard]] double smallest_rayleigh_time() const;
  [[nodiscard]] std::size_t contact_count() const;       // particle pairs exerting a force now
  [[nodiscard]] std::size_t wall_contact_count() const;  // particle-geometry contacts now
  [[nodiscard]] double mean_coordination() const;        // 2 contacts / particles
  [[nodiscard]] std::uint64_t neighbour_rebuilds() const { return rebuilds_; }

 private:
  // Runs `steps` steps (and the observers after each) in one OpenMP parallel region; adds the
  // particle count after each step to *particle_steps when given.
  void advance(std::uint64_t steps, double* particle_steps);
  // "particle source k (material '...')", for errors about what a source declared or made.
  [[nodiscard]] std::string source_name(std::size_t k) const;
  // Throws unless source k's `made` particles (in the emit buffer) fit the buffer and have
  // finite positions and velocities and radii within the source's declared range.
  void check_emitted(std::size_t k, std::size_t made) const;
  // Counts the particle in `slot`, just emitted, in insertion_overlaps() where it lies inside a body.
  void count_insertion_overlap(std::size_t slot);
  // After set-up, a particle or source of `material` with radii from `smallest_radius` joins a
  // run: it needs a model for every material it can meet, and the time step, fixed at set-up
  // for the materials and the smallest radius present then, must hold for it (`what` names the
  // call in the error); where it does, the run is set up for that radius from now on.
  void require_can_join(MaterialId material, double smallest_radius, const char* what);
  // "the time step (...) was fixed at set-up for particles of radius R m and more, of materials ...".
  [[nodiscard]] std::string set_up_for() const;
  // time_step_needed(material, radius); names in *limiting_model (when given) the contact model
  // whose critical time step sets it, or leaves it empty when the Rayleigh fraction or nothing does.
  [[nodiscard]] double step_limit(MaterialId material, double radius, std::string* limiting_model) const;
  // Throw when particles() or geometry() were changed into what the run was not set up for: a
  // radius below the one the time step was sized for, a material without its time step or its
  // models, a body without a shape. Checked at the start of each step() or run() call, the
  // particles again at neighbour-list rebuilds (with `finite_state`: and that no position or
  // velocity has blown up, in the same pass) and the bodies after the observers.
  void require_set_up_for_particles(bool finite_state) const;
  void require_set_up_for_bodies() const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::shared_ptr<PluginHost> host_;
  SimulationSettings settings_;
  std::vector<Material> materials_;
  std::vector<GeometryBody> geometry_;
  ParticleStore particles_;
  double time_ = 0.0;
  double time_step_ = 0.0;
  std::uint64_t steps_ = 0;
  std::uint64_t rebuilds_ = 0;
  bool initialised_ = false;
};

}  // namespace tilth
