// SPDX-License-Identifier: MIT
#include "tilth/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

#include "tilth/error.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace tilth {

namespace {

// One material pair's model, with the batch buffers it is handed every step.
struct PairInteraction {
  std::string model_name;
  Parameters parameters;
  std::shared_ptr<abi::ContactModel> model;
  std::size_t history_slots = 0;
  double range = 0.0;  // m, for the largest effective radius in the world
};

// Copies a contact's few history doubles; a plain loop, as memmove calls cost more than the copy.
inline void copy_history(const double* from, std::size_t stride, double* to) {
  if (stride == 3) {  // the Hertzian models' tangential displacement: let the compiler unroll it
    to[0] = from[0], to[1] = from[1], to[2] = from[2];
    return;
  }
  for (std::size_t k = 0; k < stride; ++k) to[k] = from[k];
}

// Buffers of one batch of contacts, reused from step to step so that a warm run allocates
// nothing; entries are written by index up to `count`.
struct Batch {
  std::vector<double> overlap, normal, relative_velocity, omega_i, omega_j, radius_i, radius_j, effective_radius,
      effective_mass, history, force, torque_i, torque_j, arm_i, arm_j;
  std::vector<std::uint32_t> contact;  // pair slot or wall contact index
  std::size_t count = 0;

  void prepare(std::size_t capacity, std::size_t stride) {
    count = 0;
    if (contact.size() >= capacity) return;
    for (auto* v : {&overlap, &radius_i, &radius_j, &effective_radius, &effective_mass, &arm_i, &arm_j}) v->resize(capacity);
    for (auto* v : {&normal, &relative_velocity, &omega_i, &omega_j, &force, &torque_i, &torque_j}) v->resize(3 * capacity);
    history.resize(stride * capacity);
    contact.resize(capacity);
  }
  static void put(std::vector<double>& target, std::size_t k, const Vec3& v) {
    target[3 * k] = v.x();
    target[3 * k + 1] = v.y();
    target[3 * k + 2] = v.z();
  }
  void add(std::uint32_t index, double delta, const Vec3& n, const Vec3& v, const Vec3& wi, const Vec3& wj, double ri, double rj,
           double r_eff, double m_eff, double ai, double aj, const double* stored_history, std::size_t stride) {
    const std::size_t k = count++;
    contact[k] = index;
    overlap[k] = delta;
    put(normal, k, n);
    put(relative_velocity, k, v);
    put(omega_i, k, wi);
    put(omega_j, k, wj);
    radius_i[k] = ri;
    radius_j[k] = rj;
    effective_radius[k] = r_eff;
    effective_mass[k] = m_eff;
    arm_i[k] = ai;
    arm_j[k] = aj;
    copy_history(stored_history, stride, history.data() + k * stride);
  }
  void compute(const abi::ContactModel& model, double dt, std::size_t stride) {
    if (count == 0) return;
    const abi::ContactBatch batch{count,
                                  dt,
                                  overlap.data(),
                                  normal.data(),
                                  relative_velocity.data(),
                                  omega_i.data(),
                                  omega_j.data(),
                                  radius_i.data(),
                                  radius_j.data(),
                                  effective_radius.data(),
                                  effective_mass.data(),
                                  history.data(),
                                  stride,
                                  force.data(),
                                  torque_i.data(),
                                  torque_j.data()};
    model.compute(batch);
  }
  [[nodiscard]] static Vec3 vector(const std::vector<double>& source, std::size_t k) {
    return {source[3 * k], source[3 * k + 1], source[3 * k + 2]};
  }
};

// A particle-geometry contact, keyed for carrying its history from step to step.
struct WallContact {
  GeometryId geometry;
  ParticleId particle;
  std::uint32_t element;
  std::uint32_t slot;  // particle slot this step
  [[nodiscard]] auto key() const { return std::tuple(geometry, particle, element); }
};

struct DetectedContact {
  WallContact key;
  abi::SurfaceContact surface;
};

struct Source {
  std::shared_ptr<abi::ParticleSource> source;
  MaterialId material;
};

// Splits [0, n) into `parts` contiguous ranges; range `k` is [begin, end).
std::pair<std::size_t, std::size_t> chunk(std::size_t n, int parts, int k) {
  const auto p = static_cast<std::size_t>(parts), i = static_cast<std::size_t>(k);
  return {n * i / p, n * (i + 1) / p};
}

int thread_index() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

}  // namespace

struct Simulation::Impl {
  std::vector<std::optional<PairInteraction>> pair_table;  // [a * materials + b]
  std::size_t material_count = 0;
  std::vector<Source> sources;
  std::vector<std::shared_ptr<Observer>> observers;
  std::size_t history_stride = 1;
  double max_range = 0.0;
  double skin = 0.0;
  int threads = 1;

  // Particle pairs: the half neighbour list and arrays parallel to it.
  NeighbourList neighbours;
  std::vector<std::uint32_t> pair_row;          // slot -> particle i of the pair
  std::vector<std::uint32_t> incoming_start;    // CSR over particles j: the slots whose partner is j
  std::vector<std::uint32_t> incoming_slot;
  std::vector<double> pair_history;             // [pairs * stride]
  std::vector<std::uint8_t> pair_active;        // 1 while within the model's range
  std::vector<double> pair_force, pair_torque_i, pair_torque_j;  // [3 pairs], this step
  std::vector<Vec3> position_at_build;
  std::vector<ParticleId> id_at_build;  // slot -> id when the list was built
  bool rebuild_needed = true;

  // Geometry: candidate particles per body (within reach + skin at the last rebuild), and the
  // bodies' poses then, to rebuild when a body has moved half the skin.
  std::vector<std::vector<std::uint32_t>> wall_candidates;
  std::vector<std::pair<Vec3, Quaternion>> pose_at_build;
  std::vector<WallContact> wall_contacts;
  std::vector<double> wall_history;
  std::vector<WallContact> next_wall_contacts;
  std::vector<double> next_wall_history;
  std::vector<DetectedContact> detected;
  std::vector<std::vector<std::vector<DetectedContact>>> detected_by_thread;  // [thread][body]
  std::vector<std::vector<abi::SurfaceContact>> surface_scratch;  // [thread]
  std::vector<Eigen::Matrix3d> to_world;  // [body] this step's rotation
  std::vector<abi::NewParticle> fresh = std::vector<abi::NewParticle>(256);

  std::vector<std::vector<Batch>> pair_batches;  // [thread][pair type]
  std::vector<Batch> wall_batches;               // [pair type]
  std::vector<std::size_t> active_by_thread;
  std::size_t active_pairs = 0;
  bool forces_valid = false;
  double range_radius = 0.0;  // m, the largest sphere radius the ranges were computed for

  // Asks every model how far it reaches for spheres up to `largest_radius` (R* <= R of the
  // larger sphere, and R* = R against a wall).
  void update_ranges(double largest_radius) {
    max_range = 0.0;
    for (auto& entry : pair_table) {
      if (!entry) continue;
      entry->range = entry->model->interaction_range(largest_radius);
      if (!(entry->range >= 0.0) || !std::isfinite(entry->range))
        throw Error(fmt::format("contact model '{}' declares an invalid interaction range", entry->model_name));
      max_range = std::max(max_range, entry->range);
    }
    range_radius = largest_radius;
  }
};

Simulation::Simulation(std::shared_ptr<PluginHost> host) : impl_(std::make_unique<Impl>()), host_(std::move(host)) {
  if (!host_) throw Error("a simulation needs a plugin host");
}
Simulation::~Simulation() = default;

MaterialId Simulation::add_material(const Material& material) {
  if (initialised_) throw Error("materials must be added before the first step");
  material.validate();
  for (const auto& existing : materials_)
    if (existing.name == material.name) throw Error(fmt::format("material '{}' is defined twice", material.name));
  materials_.push_back(material);
  // Grow the square pair table, keeping its entries.
  const std::size_t n = materials_.size();
  std::vector<std::optional<PairInteraction>> table(n * n);
  for (std::size_t a = 0; a + 1 < n; ++a)
    for (std::size_t b = 0; b + 1 < n; ++b) table[a * n + b] = std::move(impl_->pair_table[a * (n - 1) + b]);
  impl_->pair_table = std::move(table);
  impl_->material_count = n;
  return static_cast<MaterialId>(n - 1);
}

MaterialId Simulation::material_id(const std::string& name) const {
  for (std::size_t k = 0; k < materials_.size(); ++k)
    if (materials_[k].name == name) return static_cast<MaterialId>(k);
  throw Error(fmt::format("unknown material '{}'", name));
}

void Simulation::set_interaction(MaterialId a, MaterialId b, const std::string& model, const Parameters& parameters) {
  if (initialised_) throw Error("interactions must be set before the first step");
  if (a >= materials_.size() || b >= materials_.size()) throw Error("set_interaction: material id out of range");
  const abi::PairSetup setup{materials_[a].properties(), materials_[b].properties(), parameters.view()};
  PairInteraction interaction{model, parameters, host_->create_contact_model(model, setup), 0, 0.0};
  interaction.history_slots = interaction.model->history_slots();
  const std::size_t n = materials_.size();
  impl_->pair_table[a * n + b] = interaction;
  impl_->pair_table[b * n + a] = interaction;
}

GeometryId Simulation::add_geometry(GeometryBody body) {
  if (!body.shape) throw Error(fmt::format("geometry '{}' has no shape", body.name));
  if (body.dynamics && (!(body.dynamics->mass > 0.0) || (body.dynamics->free_rotation && !(body.dynamics->principal_inertia.array() > 0.0).all())))
    throw Error(fmt::format("geometry '{}': a moving body needs a positive mass (and positive inertia to rotate)", body.name));
  if (body.material >= materials_.size()) throw Error(fmt::format("geometry '{}': material id out of range", body.name));
  if (initialised_) {
    // Added during a run: every particle material must already have a model for this wall.
    std::vector<bool> present(materials_.size(), false);
    for (MaterialId m : particles_.material) present[m] = true;
    for (const auto& s : impl_->sources) present[s.material] = true;
    for (std::size_t m = 0; m < materials_.size(); ++m)
      if (present[m] && !impl_->pair_table[m * materials_.size() + body.material])
        throw Error(fmt::format("geometry '{}': no interaction is defined between materials '{}' and '{}'", body.name,
                                materials_[m].name, materials_[body.material].name));
  }
  geometry_.push_back(std::move(body));
  // Its contact candidates come with the next neighbour-list rebuild, so force one.
  impl_->rebuild_needed = true;
  return static_cast<GeometryId>(geometry_.size() - 1);
}

GeometryId Simulation::geometry_id(const std::string& name) const {
  for (std::size_t k = 0; k < geometry_.size(); ++k)
    if (geometry_[k].name == name) return static_cast<GeometryId>(k);
  throw Error(fmt::format("unknown geometry '{}'", name));
}

void Simulation::add_source(std::shared_ptr<abi::ParticleSource> source, MaterialId material) {
  if (!source) throw Error("add_source: null source");
  if (material >= materials_.size()) throw Error("add_source: material id out of range");
  impl_->sources.push_back({std::move(source), material});
}

bool Simulation::sources_finished() const {
  return std::all_of(impl_->sources.begin(), impl_->sources.end(), [](const Source& s) { return s.source->finished(); });
}

std::size_t Simulation::add_particle(const Vec3& position, double radius, MaterialId material, const Vec3& velocity) {
  if (material >= materials_.size()) throw Error("add_particle: material id out of range");
  if (!(radius > 0.0)) throw Error(fmt::format("add_particle: radius must be positive, got {}", radius));
  impl_->rebuild_needed = true;
  impl_->forces_valid = false;
  return particles_.add(position, radius, materials_[material].density, material, velocity);
}

void Simulation::add_observer(std::shared_ptr<Observer> observer) {
  if (!observer) throw Error("add_observer: null observer");
  if (initialised_) observer->on_start(*this);  // joined after set-up: it starts now
  impl_->observers.push_back(std::move(observer));
}

std::size_t Simulation::contact_count() const { return impl_->active_pairs; }
std::size_t Simulation::wall_contact_count() const { return impl_->wall_contacts.size(); }
double Simulation::mean_coordination() const {
  return particles_.empty() ? 0.0 : 2.0 * static_cast<double>(impl_->active_pairs) / static_cast<double>(particles_.size());
}

void Simulation::initialise() {
  if (initialised_) return;
  auto& impl = *impl_;
  // Radii present now or later, and which materials they are made of.
  double min_radius = std::numeric_limits<double>::infinity(), max_radius = 0.0;
  std::vector<bool> particle_material(materials_.size(), false);
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    min_radius = std::min(min_radius, particles_.radius[k]);
    max_radius = std::max(max_radius, particles_.radius[k]);
    particle_material[particles_.material[k]] = true;
  }
  for (const auto& s : impl.sources) {
    min_radius = std::min(min_radius, s.source->min_radius());
    max_radius = std::max(max_radius, s.source->max_radius());
    particle_material[s.material] = true;
  }
  if (max_radius == 0.0) throw Error("the simulation has no particles and no particle source");

  // Every pair of materials that can meet needs a model.
  const std::size_t n = materials_.size();
  for (std::size_t a = 0; a < n; ++a) {
    if (!particle_material[a]) continue;
    for (std::size_t b = 0; b < n; ++b) {
      const bool meets = particle_material[b] ||
                         std::any_of(geometry_.begin(), geometry_.end(), [&](const GeometryBody& g) { return g.material == b; });
      if (meets && !impl.pair_table[a * n + b])
        throw Error(fmt::format("no interaction is defined between materials '{}' and '{}'", materials_[a].name, materials_[b].name));
    }
  }

  double dt_limit = std::numeric_limits<double>::infinity();
  impl.history_stride = 1;
  impl.update_ranges(max_radius);
  for (auto& entry : impl.pair_table)
    if (entry) impl.history_stride = std::max(impl.history_stride, entry->history_slots);
  for (std::size_t a = 0; a < n; ++a) {
    if (!particle_material[a]) continue;
    const double mass = materials_[a].density * 4.0 / 3.0 * std::numbers::pi * min_radius * min_radius * min_radius;
    for (std::size_t b = 0; b < n; ++b)
      if (auto& entry = impl.pair_table[a * n + b]; entry) dt_limit = std::min(dt_limit, entry->model->critical_time_step(min_radius, mass));
  }
  if (settings_.time_step) {
    if (!(*settings_.time_step > 0.0)) throw Error("time_step must be positive");
    time_step_ = *settings_.time_step;
  } else {
    double rayleigh = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < n; ++a)
      if (particle_material[a]) rayleigh = std::min(rayleigh, rayleigh_time(materials_[a], min_radius));
    time_step_ = settings_.rayleigh_fraction * rayleigh;
  }
  time_step_ = std::min(time_step_, dt_limit);
  impl.skin = settings_.skin > 0.0 ? settings_.skin : 0.2 * min_radius;
  impl.threads = std::max(1, settings_.threads);
  impl.pair_batches.assign(static_cast<std::size_t>(impl.threads), std::vector<Batch>(impl.pair_table.size()));
  impl.wall_batches.assign(impl.pair_table.size(), Batch{});
  impl.active_by_thread.assign(static_cast<std::size_t>(impl.threads), 0);
  impl.detected_by_thread.assign(static_cast<std::size_t>(impl.threads), {});
  impl.surface_scratch.assign(static_cast<std::size_t>(impl.threads), std::vector<abi::SurfaceContact>(8));
  initialised_ = true;
  for (auto& observer : impl.observers) observer->on_start(*this);
}

namespace {

double effective(double a, double b) { return a * b / (a + b); }

}  // namespace

void Simulation::step() {
  initialise();
  auto& impl = *impl_;
  auto& p = particles_;
  const double dt = time_step_;
  const Vec3 gravity = settings_.gravity;
  const std::size_t stride = impl.history_stride;
  const std::size_t n_materials = materials_.size();
  const int threads = impl.threads;

  // Reach (m) of a body's contacts with particles: the largest sphere plus the model's range.
  auto body_reach = [&](const GeometryBody& body, std::size_t k) {
    return p.radius[k] + impl.pair_table[p.material[k] * n_materials + body.material]->range;
  };
  auto body_moves = [](const GeometryBody& body) {
    return body.dynamics.has_value() || body.velocity.squaredNorm() > 0.0 || body.angular_velocity.squaredNorm() > 0.0;
  };
  auto bounded = [](const GeometryBody& body) {
    double lower[3], upper[3];
    body.shape->bounds(lower, upper);
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(lower[d]) || !std::isfinite(upper[d])) return false;
    return true;
  };

  auto rebuild = [&] {
    // Old contacts by stable ids, to carry their history into the new list.
    struct Carried {
      ParticleId a, b;
      std::size_t offset;
    };
    std::vector<Carried> carried;
    const auto& old_list = impl.neighbours;
    if (!impl.pair_active.empty())
      for (std::size_t s = 0; s < old_list.partner.size(); ++s)
        if (impl.pair_active[s] != 0) carried.push_back({impl.id_at_build[impl.pair_row[s]], impl.id_at_build[old_list.partner[s]], s * stride});
    std::vector<double> old_history = std::move(impl.pair_history);

    // Remove particles that left the domain.
    if (settings_.domain) {
      const auto& [lower, upper] = *settings_.domain;
      std::vector<bool> remove(p.size(), false);
      bool any = false;
      for (std::size_t k = 0; k < p.size(); ++k) {
        remove[k] = ((p.position[k].array() < lower.array()) || (p.position[k].array() > upper.array())).any();
        any = any || remove[k];
      }
      if (any) p.remove_if(remove);
    }
    // A sphere larger than any seen so far (added by code) may reach further.
    const double largest = p.radius.empty() ? 0.0 : *std::max_element(p.radius.begin(), p.radius.end());
    if (largest > impl.range_radius) impl.update_ranges(largest);
    impl.neighbours.build(p.position, p.radius, impl.max_range + impl.skin);
    const auto& list = impl.neighbours;
    const std::size_t pairs = list.pair_count(), n = p.size();
    impl.pair_history.assign(pairs * stride, 0.0);
    impl.pair_active.assign(pairs, 0);
    impl.pair_force.assign(3 * pairs, 0.0);
    impl.pair_torque_i.assign(3 * pairs, 0.0);
    impl.pair_torque_j.assign(3 * pairs, 0.0);
    impl.pair_row.resize(pairs);
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t s = list.row_start[i]; s < list.row_start[i + 1]; ++s) impl.pair_row[s] = static_cast<std::uint32_t>(i);
    // The transpose, so each particle gathers its forces itself, in a fixed order.
    impl.incoming_start.assign(n + 1, 0);
    for (std::uint32_t j : list.partner) ++impl.incoming_start[j + 1];
    for (std::size_t j = 0; j < n; ++j) impl.incoming_start[j + 1] += impl.incoming_start[j];
    impl.incoming_slot.resize(pairs);
    {
      std::vector<std::uint32_t> fill(impl.incoming_start.begin(), impl.incoming_start.end() - 1);
      for (std::size_t s = 0; s < pairs; ++s) impl.incoming_slot[fill[list.partner[s]]++] = static_cast<std::uint32_t>(s);
    }
    auto by_ids = [](const Carried& x, const Carried& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); };
    if (!std::is_sorted(carried.begin(), carried.end(), by_ids)) std::sort(carried.begin(), carried.end(), by_ids);
    std::size_t next = 0;
    for (std::size_t s = 0; s < pairs && next < carried.size(); ++s) {
      const Carried key{p.id[impl.pair_row[s]], p.id[list.partner[s]], 0};
      while (next < carried.size() && by_ids(carried[next], key)) ++next;
      if (next < carried.size() && !by_ids(key, carried[next])) {
        std::copy_n(old_history.data() + carried[next].offset, stride, impl.pair_history.data() + s * stride);
        impl.pair_active[s] = 1;
      }
    }
    // Geometry candidates: particles that can touch a body before the next rebuild.
    impl.wall_candidates.assign(geometry_.size(), {});
    impl.pose_at_build.clear();
    for (GeometryId g = 0; g < geometry_.size(); ++g) {
      const GeometryBody& body = geometry_[g];
      impl.pose_at_build.emplace_back(body.position, body.orientation);
      auto& candidates = impl.wall_candidates[g];
      // An unbounded body that moves (a tilting plane) is checked against everything.
      const bool check_all = body_moves(body) && !bounded(body);
      double lower[3], upper[3];
      body.shape->bounds(lower, upper);
      const Eigen::Matrix3d to_local = body.orientation.conjugate().toRotationMatrix();
      for (std::size_t k = 0; k < n; ++k) {
        if (!check_all) {
          const Vec3 local = to_local * (p.position[k] - body.position);
          const double reach = body_reach(body, k) + impl.skin;
          bool outside = false;
          for (int d = 0; d < 3; ++d) outside = outside || local[d] + reach < lower[d] || local[d] - reach > upper[d];
          if (outside) continue;
        }
        candidates.push_back(static_cast<std::uint32_t>(k));
      }
    }
    impl.position_at_build = p.position;
    impl.id_at_build = p.id;
    impl.rebuild_needed = false;
    ++rebuilds_;
  };

  auto maybe_rebuild = [&] {
    if (!impl.rebuild_needed) {
      const double limit_sq = 0.25 * impl.skin * impl.skin;
      double worst = 0.0;
      const std::size_t n = p.size();
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : worst)
      for (std::size_t k = 0; k < n; ++k) worst = std::max(worst, (p.position[k] - impl.position_at_build[k]).squaredNorm());
      impl.rebuild_needed = worst > limit_sq;
      // Bounded bodies move a point of theirs at most |dx| + |dtheta| * (their extent).
      for (GeometryId g = 0; g < geometry_.size() && !impl.rebuild_needed; ++g) {
        const GeometryBody& body = geometry_[g];
        if (!body_moves(body) || !bounded(body)) continue;
        double lower[3], upper[3];
        body.shape->bounds(lower, upper);
        const double extent = std::max(Vec3(lower[0], lower[1], lower[2]).norm(), Vec3(upper[0], upper[1], upper[2]).norm());
        const auto& [position, orientation] = impl.pose_at_build[g];
        const double moved = (body.position - position).norm() + body.orientation.angularDistance(orientation) * extent;
        impl.rebuild_needed = moved > 0.5 * impl.skin;
      }
    }
    if (impl.rebuild_needed) rebuild();
  };

  auto compute_forces = [&] {
    const std::size_t n = p.size();
    const auto& list = impl.neighbours;
    const std::size_t pairs = list.pair_count();

    // Pairs: each thread gathers the contacts of a contiguous range of slots into its batches,
    // calls the models, and writes every slot's force and torques. Each contact is computed on
    // its own, so the result does not depend on the number of threads.
#pragma omp parallel num_threads(threads)
    {
      const int t = thread_index();
      const auto [first, last] = chunk(pairs, threads, t);
      auto& batches = impl.pair_batches[static_cast<std::size_t>(t)];
      for (auto& batch : batches) batch.prepare(last - first, stride);
      for (std::size_t s = first; s < last; ++s) {
        const std::size_t i = impl.pair_row[s], j = list.partner[s];
        const std::size_t type = p.material[i] * n_materials + p.material[j];
        const PairInteraction& interaction = *impl.pair_table[type];
        const Vec3 offset = p.position[i] - p.position[j];
        const double distance_sq = offset.squaredNorm();
        const double reach = p.radius[i] + p.radius[j] + interaction.range;
        double* history = impl.pair_history.data() + s * stride;
        if (distance_sq >= reach * reach) {
          if (impl.pair_active[s] != 0) {
            std::fill(history, history + stride, 0.0);  // the contact ended: forget it
            impl.pair_active[s] = 0;
            std::fill_n(impl.pair_force.data() + 3 * s, 3, 0.0);
            std::fill_n(impl.pair_torque_i.data() + 3 * s, 3, 0.0);
            std::fill_n(impl.pair_torque_j.data() + 3 * s, 3, 0.0);
          }
          continue;
        }
        impl.pair_active[s] = 1;
        const double distance = std::sqrt(distance_sq);
        const Vec3 normal = distance > 0.0 ? Vec3(offset * (1.0 / distance)) : Vec3::UnitZ();
        const double overlap = p.radius[i] + p.radius[j] - distance;
        const double arm_i = p.radius[i] - 0.5 * overlap, arm_j = p.radius[j] - 0.5 * overlap;
        const Vec3 relative = p.velocity[i] - p.velocity[j] - (arm_i * p.angular_velocity[i] + arm_j * p.angular_velocity[j]).cross(normal);
        batches[type].add(static_cast<std::uint32_t>(s), overlap, normal, relative, p.angular_velocity[i], p.angular_velocity[j],
                          p.radius[i], p.radius[j], effective(p.radius[i], p.radius[j]), effective(p.mass[i], p.mass[j]), arm_i,
                          arm_j, history, stride);
      }
      std::size_t active = 0;
      for (std::size_t type = 0; type < batches.size(); ++type) {
        Batch& batch = batches[type];
        if (batch.count == 0) continue;
        batch.compute(*impl.pair_table[type]->model, dt, stride);
        for (std::size_t c = 0; c < batch.count; ++c) {
          const std::size_t s = batch.contact[c];
          copy_history(batch.history.data() + c * stride, stride, impl.pair_history.data() + s * stride);
          const Vec3 f = Batch::vector(batch.force, c);
          const Vec3 moment = Batch::vector(batch.normal, c).cross(f);
          Batch::put(impl.pair_force, s, f);
          Batch::put(impl.pair_torque_i, s, Batch::vector(batch.torque_i, c) - batch.arm_i[c] * moment);
          Batch::put(impl.pair_torque_j, s, Batch::vector(batch.torque_j, c) - batch.arm_j[c] * moment);
          if (f.squaredNorm() > 0.0 || batch.overlap[c] > 0.0) ++active;
        }
      }
      impl.active_by_thread[static_cast<std::size_t>(t)] = active;

#pragma omp barrier
      // Each particle sums its own pair forces, outgoing then incoming, in slot order.
      const auto [begin, end] = chunk(n, threads, t);
      for (std::size_t i = begin; i < end; ++i) {
        Vec3 force = p.mass[i] * gravity, torque = Vec3::Zero();
        for (std::uint32_t s = list.row_start[i]; s < list.row_start[i + 1]; ++s) {
          if (impl.pair_active[s] == 0) continue;
          force += Batch::vector(impl.pair_force, s);
          torque += Batch::vector(impl.pair_torque_i, s);
        }
        for (std::uint32_t k = impl.incoming_start[i]; k < impl.incoming_start[i + 1]; ++k) {
          const std::uint32_t s = impl.incoming_slot[k];
          if (impl.pair_active[s] == 0) continue;
          force -= Batch::vector(impl.pair_force, s);
          torque += Batch::vector(impl.pair_torque_j, s);
        }
        p.force[i] = force;
        p.torque[i] = torque;
      }

      // Geometry: detect this step's contacts among each body's candidates.
      auto& found_by_body = impl.detected_by_thread[static_cast<std::size_t>(t)];
      found_by_body.resize(geometry_.size());
      auto& found = impl.surface_scratch[static_cast<std::size_t>(t)];
      for (GeometryId g = 0; g < geometry_.size(); ++g) {
        const GeometryBody& body = geometry_[g];
        const auto& candidates = impl.wall_candidates[g];
        const Eigen::Matrix3d to_local = body.orientation.conjugate().toRotationMatrix();
        const auto [c_begin, c_end] = chunk(candidates.size(), threads, t);
        auto& found_here = found_by_body[g];
        found_here.clear();
        for (std::size_t c = c_begin; c < c_end; ++c) {
          const std::size_t k = candidates[c];
          const Vec3 local = to_local * (p.position[k] - body.position);
          const double range = impl.pair_table[p.material[k] * n_materials + body.material]->range;
          std::size_t count = body.shape->find_contacts(local.data(), p.radius[k], range, found.data(), found.size());
          if (count > found.size()) {
            found.resize(count);
            count = body.shape->find_contacts(local.data(), p.radius[k], range, found.data(), found.size());
          }
          for (std::size_t e = 0; e < count; ++e)
            found_here.push_back({{g, p.id[k], found[e].element, static_cast<std::uint32_t>(k)}, found[e]});
        }
      }
    }
    impl.active_pairs = 0;
    for (std::size_t a : impl.active_by_thread) impl.active_pairs += a;

    // Wall contacts in (body, particle, element) order, whatever the thread count.
    auto& detected = impl.detected;
    detected.clear();
    for (GeometryId g = 0; g < geometry_.size(); ++g)
      for (const auto& by_body : impl.detected_by_thread) detected.insert(detected.end(), by_body[g].begin(), by_body[g].end());
    auto by_key = [](const DetectedContact& x, const DetectedContact& y) { return x.key.key() < y.key.key(); };
    if (!std::is_sorted(detected.begin(), detected.end(), by_key)) std::stable_sort(detected.begin(), detected.end(), by_key);
    impl.next_wall_contacts.clear();
    impl.next_wall_history.assign(detected.size() * stride, 0.0);
    for (std::size_t c = 0, old = 0; c < detected.size(); ++c) {
      const auto key = detected[c].key.key();
      while (old < impl.wall_contacts.size() && impl.wall_contacts[old].key() < key) ++old;
      if (old < impl.wall_contacts.size() && impl.wall_contacts[old].key() == key)
        copy_history(impl.wall_history.data() + old * stride, stride, impl.next_wall_history.data() + c * stride);
      impl.next_wall_contacts.push_back(detected[c].key);
    }
    for (auto& batch : impl.wall_batches) batch.prepare(detected.size(), stride);
    impl.to_world.clear();
    for (const auto& body : geometry_) impl.to_world.push_back(body.orientation.toRotationMatrix());
    for (std::size_t c = 0; c < detected.size(); ++c) {
      const WallContact& contact = detected[c].key;
      const GeometryBody& body = geometry_[contact.geometry];
      const Eigen::Matrix3d& rotation = impl.to_world[contact.geometry];
      const std::size_t k = contact.slot;
      const abi::SurfaceContact& s = detected[c].surface;
      const Vec3 point = rotation * Vec3(s.point[0], s.point[1], s.point[2]) + body.position;
      const Vec3 normal = rotation * Vec3(s.normal[0], s.normal[1], s.normal[2]);
      const double arm = p.radius[k] - s.overlap;
      const Vec3 relative = p.velocity[k] - arm * p.angular_velocity[k].cross(normal) - body.surface_velocity(point);
      impl.wall_batches[p.material[k] * n_materials + body.material].add(
          static_cast<std::uint32_t>(c), s.overlap, normal, relative, p.angular_velocity[k], body.angular_velocity, p.radius[k], 0.0,
          p.radius[k], p.mass[k], arm, 0.0, impl.next_wall_history.data() + c * stride, stride);
    }
    for (auto& body : geometry_) body.force.setZero(), body.torque.setZero();
    for (std::size_t type = 0; type < impl.wall_batches.size(); ++type) {
      Batch& batch = impl.wall_batches[type];
      if (batch.count == 0) continue;
      batch.compute(*impl.pair_table[type]->model, dt, stride);
      for (std::size_t b = 0; b < batch.count; ++b) {
        const std::size_t c = batch.contact[b];
        copy_history(batch.history.data() + b * stride, stride, impl.next_wall_history.data() + c * stride);
        const WallContact& contact = detected[c].key;
        GeometryBody& body = geometry_[contact.geometry];
        const std::size_t k = contact.slot;
        const Vec3 f = Batch::vector(batch.force, b);
        const Vec3 normal = Batch::vector(batch.normal, b);
        p.force[k] += f;
        p.torque[k] += Batch::vector(batch.torque_i, b) - batch.arm_i[b] * normal.cross(f);
        const Vec3 point = p.position[k] - batch.arm_i[b] * normal;
        body.force -= f;
        body.torque += (point - body.position).cross(-f) + Batch::vector(batch.torque_j, b);
      }
    }
    std::swap(impl.wall_contacts, impl.next_wall_contacts);
    std::swap(impl.wall_history, impl.next_wall_history);
    impl.forces_valid = true;
  };

  auto kick = [&](double half_dt) {
    const std::size_t n = p.size();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t k = 0; k < n; ++k) {
      if ((p.flags[k] & particle_fixed_translation) == 0) p.velocity[k] += (half_dt / p.mass[k]) * p.force[k];
      if ((p.flags[k] & particle_fixed_rotation) == 0) p.angular_velocity[k] += (half_dt / p.inertia[k]) * p.torque[k];
    }
  };

  if (!impl.forces_valid) {
    maybe_rebuild();
    compute_forces();
  }

  // First half kick and drift.
  kick(0.5 * dt);
  {
    const std::size_t n = p.size();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t k = 0; k < n; ++k) p.position[k] += dt * p.velocity[k];
  }
  for (auto& body : geometry_) {
    body.kick(0.5 * dt, gravity);
    body.advance(dt);
  }
  time_ += dt;
  ++steps_;

  // New particles from the sources.
  for (auto& s : impl.sources) {
    if (s.source->finished()) continue;
    auto& fresh = impl.fresh;
    const abi::ParticleView view{p.size(), p.position.empty() ? nullptr : p.position[0].data(), p.radius.data()};
    const std::size_t made = s.source->emit(time_, view, fresh.data(), fresh.size());
    for (std::size_t k = 0; k < made; ++k) {
      const auto& f = fresh[k];
      p.add(Vec3(f.position[0], f.position[1], f.position[2]), f.radius, materials_[s.material].density, s.material,
            Vec3(f.velocity[0], f.velocity[1], f.velocity[2]));
    }
    if (made > 0) impl.rebuild_needed = true;
  }

  maybe_rebuild();
  compute_forces();

  // Second half kick.
  kick(0.5 * dt);
  for (auto& body : geometry_) body.kick(0.5 * dt, gravity);
  for (auto& observer : impl.observers) observer->on_step(*this);
}

RunResult Simulation::run(const StopConditions& stop) {
  initialise();
  if (!stop.end_time && !stop.max_steps && !stop.kinetic_energy_per_particle && !stop.max_speed)
    throw Error("a run needs at least one stop condition");
  const auto started = std::chrono::steady_clock::now();
  const double start_time = time_;
  const std::uint64_t start_steps = steps_;
  double particle_steps = 0.0;
  RunResult result;
  const std::uint64_t interval = std::max<std::uint64_t>(1, stop.check_interval);
  while (result.stop_reason.empty()) {
    if (stop.end_time && time_ + 0.5 * time_step_ > *stop.end_time) {
      result.stop_reason = "end_time";
      break;
    }
    if (stop.max_steps && steps_ - start_steps >= *stop.max_steps) {
      result.stop_reason = "max_steps";
      break;
    }
    step();
    particle_steps += static_cast<double>(particles_.size());
    if ((steps_ - start_steps) % interval != 0 || time_ < stop.settle_after || !sources_finished() || particles_.empty()) continue;
    if (stop.kinetic_energy_per_particle &&
        particles_.kinetic_energy() / static_cast<double>(particles_.size()) < *stop.kinetic_energy_per_particle)
      result.stop_reason = "kinetic_energy";
    else if (stop.max_speed && particles_.max_speed() < *stop.max_speed)
      result.stop_reason = "max_speed";
  }
  result.steps = steps_ - start_steps;
  result.simulated_time = time_ - start_time;
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  result.particle_steps_per_second = result.wall_seconds > 0.0 ? particle_steps / result.wall_seconds : 0.0;
  for (auto& observer : impl_->observers) observer->on_finish(*this);
  return result;
}

}  // namespace tilth
