// SPDX-License-Identifier: MIT
#include "tilth/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

#include "tilth/error.hpp"
#include "vector_growth.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif
#ifdef __linux__
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace tilth {

namespace {

// One material pair's model, with the batch buffers it is handed every step.
struct PairInteraction {
  std::string model_name;
  Parameters parameters;
  std::shared_ptr<abi::ContactModel> model;
  std::size_t history_slots = 0;
};

// Copies a contact's few history doubles; a plain loop, as memmove calls cost more than the copy.
inline void copy_history(const double* from, std::size_t stride, double* to) {
  if (stride == 3) {  // the Hertzian models' tangential displacement: let the compiler unroll it
    to[0] = from[0], to[1] = from[1], to[2] = from[2];
    return;
  }
  for (std::size_t k = 0; k < stride; ++k) to[k] = from[k];
}

// A stable counting sort of the indices 0..count-1 by key_of(index) < key_count: `order` lists
// them grouped by key, ascending, in index order within a key, and start[key] is where the
// key's group begins (key_count + 1 entries, the last one count).
template <class KeyOf>
void group_by_key(std::size_t count, std::size_t key_count, KeyOf&& key_of, std::vector<std::uint32_t>& start,
                  std::vector<std::uint32_t>& order) {
  start.assign(key_count + 1, 0);
  for (std::size_t c = 0; c < count; ++c) ++start[key_of(c) + 1];
  for (std::size_t key = 0; key < key_count; ++key) start[key + 1] += start[key];
  order.resize(count);
  // Filled through start[key], which ends at the next group's start: shifted back after.
  for (std::size_t c = 0; c < count; ++c) order[start[key_of(c)]++] = static_cast<std::uint32_t>(c);
  for (std::size_t key = key_count; key > 0; --key) start[key] = start[key - 1];
  start[0] = 0;
}

// Contacts a pair batch holds before it is computed: its buffers (about 30 doubles a contact)
// then stay in the core's cache.
constexpr std::size_t pair_batch_capacity = 256;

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

// A particle slot that does not exist (of an id with no slot in the old list).
constexpr auto absent_slot = std::numeric_limits<std::uint32_t>::max();

// The larger of two squared displacements; a NaN sticks (std::max would drop it), so that a
// blown-up particle is seen at the rebuild check.
inline double larger_or_nan(double worst, double x) { return x > worst || std::isnan(x) ? x : worst; }

// The first of particle k's state vectors that is not finite ("position", "velocity" or
// "angular velocity"), or nullptr when all are.
const char* non_finite_state(const ParticleStore& p, std::size_t k) {
  return !p.position[k].allFinite()           ? "position"
         : !p.velocity[k].allFinite()         ? "velocity"
         : !p.angular_velocity[k].allFinite() ? "angular velocity"
                                              : nullptr;
}

// Throws if particle k's position or velocity is not finite: a run that has blown up (most
// often a time step too large for its stiffest contact) must stop, not go on with NaN.
void require_finite_particle(const ParticleStore& p, std::size_t k, std::uint64_t step, double time, double time_step) {
  const char* what = non_finite_state(p, k);
  if (what == nullptr) return;
  const Vec3& value = what[0] == 'p' ? p.position[k] : what[0] == 'v' ? p.velocity[k] : p.angular_velocity[k];
  throw Error(fmt::format("particle {} has a non-finite {} ({}, {}, {}) at step {} (t = {} s): the run has blown up; "
                          "try a smaller time step (now {} s)",
                          p.id[k], what, value.x(), value.y(), value.z(), step, time, time_step));
}

// The contacts of a sphere (centre in the shape's frame, m) with a shape, found into `scratch`,
// which grows once if the shape asks for more room; a shape that asks for more again is read no
// further than what it was given.
std::size_t find_surface_contacts(const abi::GeometryShape& shape, const Vec3& local_centre, double radius, double range,
                                  std::vector<abi::SurfaceContact>& scratch) {
  std::size_t count = shape.find_contacts(local_centre.data(), radius, range, scratch.data(), scratch.size());
  if (count > scratch.size()) {
    scratch.resize(count);
    count = std::min(shape.find_contacts(local_centre.data(), radius, range, scratch.data(), scratch.size()), scratch.size());
  }
  return count;
}

// A body whose pose or motion is not finite would move its contacts to NaN without a word.
void require_finite_body(const GeometryBody& body, double time) {
  const char* what = !body.position.allFinite()           ? "position"
                     : !body.orientation.coeffs().allFinite() ? "orientation"
                     : !body.velocity.allFinite()         ? "velocity"
                     : !body.angular_velocity.allFinite() ? "angular velocity"
                                                          : nullptr;
  if (what != nullptr) throw Error(fmt::format("geometry '{}' at t = {} s has a non-finite {}", body.name, time, what));
}

void require_finite_state(const ParticleStore& p, std::uint64_t step, double time, double time_step) {
  for (std::size_t k = 0; k < p.size(); ++k) require_finite_particle(p, k, step, time, time_step);
}

// Index of the contact between materials a and b in the per-pair tables of n materials.
constexpr std::size_t material_pair(std::size_t a, std::size_t b, std::size_t n) { return a * n + b; }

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

// Threads in the current team: at most the number asked for, fewer when the OpenMP runtime
// gives fewer (a nested region, OMP_THREAD_LIMIT), so work is split by this, not by the request.
int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  __asm__ __volatile__("yield");
#endif
}

// How long the step's barriers may spin before their threads sleep, and how long they spin
// now (adjusted by every wait).
struct SpinPolicy {
  std::int64_t limit_ns = 0;  // 0: sleep at once; < 0: never sleep
  std::atomic<std::int64_t> budget_ns{0};
  std::atomic<std::uint32_t> waits{0};
};

// From OMP_WAIT_POLICY, as OpenMP reads it: PASSIVE sleeps at once, ACTIVE spins and never
// sleeps (for a machine kept for this run); otherwise spinning adapts, up to 500 us. On these
// virtual machines a futex sleep and wake-up costs tens of microseconds, and the stepping
// thread's serial work (a rebuild's join, the wall contacts' merge) often outlasts 50 us: with
// that limit a pour's threads slept 2.5 times a step, and the 500 us limit made a 2-thread pour
// 3.6 % faster (as fast as ACTIVE), while a descheduled partner still halves it to nothing.
std::int64_t spin_limit_ns() {
  std::string policy;
  if (const char* value = std::getenv("OMP_WAIT_POLICY"); value != nullptr)
    for (const char* c = value; *c != '\0'; ++c) policy += static_cast<char>(std::tolower(static_cast<unsigned char>(*c)));
  if (policy == "passive") return 0;
  if (policy == "active") return -1;
  return 500'000;
}

// The barrier of the step's parallel region. A thread that arrives early spins for a while,
// then sleeps in the kernel (futex) until the last one arrives. How long it spins adapts to
// whether spinning works: a wait that ends while spinning (the partners were just behind, the
// usual imbalance of a phase on an idle machine) doubles the budget, up to the limit, so such
// waits cost no sleep and wake-up; a spin that runs out halves it, down to none, so that where
// the partners are not running (descheduled by another process, or waiting for this very core)
// a thread gives its core back at once instead of spinning on it, which is what stalled the
// step on a busy machine. With no budget left, one wait in 64 still spins briefly, to notice
// when the machine is free again. Waits of different kinds (for a parallel phase, for the
// stepping thread's rebuild, for its observers) keep budgets of their own.
class StepBarrier {
 public:
  // Returns when `team` threads have called it.
  void wait(int team, SpinPolicy& policy) {
    std::atomic_ref<std::uint32_t> generation(generation_);
    const std::uint32_t current = generation.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == team) {
      arrived_.store(0, std::memory_order_relaxed);  // before anyone can see the new generation
      generation.store(current + 1, std::memory_order_seq_cst);
      if (sleepers_.load(std::memory_order_seq_cst) > 0) unpark_all();
      return;
    }
    const std::int64_t limit = policy.limit_ns;
    if (limit < 0) {
      while (generation.load(std::memory_order_acquire) == current) cpu_relax();
      return;
    }
    std::int64_t budget = 0;
    if (limit > 0) {
      budget = policy.budget_ns.load(std::memory_order_relaxed);
      if (budget == 0 && policy.waits.fetch_add(1, std::memory_order_relaxed) % 64 == 0) budget = limit / 8;
    }
    if (budget > 0) {
      using clock = std::chrono::steady_clock;
      const auto give_up = clock::now() + std::chrono::nanoseconds(budget);
      for (unsigned k = 1;; ++k) {
        if (generation.load(std::memory_order_acquire) != current) {
          policy.budget_ns.store(std::min(limit, 2 * budget), std::memory_order_relaxed);
          return;
        }
        cpu_relax();
        if (k % 32 == 0 && clock::now() > give_up) break;
      }
      policy.budget_ns.store(budget / 2 < 1'000 ? 0 : budget / 2, std::memory_order_relaxed);
    }
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    while (generation.load(std::memory_order_seq_cst) == current) park(current);
    sleepers_.fetch_sub(1, std::memory_order_relaxed);
  }

 private:
  void park(std::uint32_t current) {
#ifdef __linux__
    // Returns at once unless the generation is still `current` (no lost wake-up).
    syscall(SYS_futex, &generation_, FUTEX_WAIT_PRIVATE, current, nullptr, nullptr, 0);
#else
    std::atomic_ref<std::uint32_t>(generation_).wait(current, std::memory_order_seq_cst);
#endif
  }
  void unpark_all() {
#ifdef __linux__
    syscall(SYS_futex, &generation_, FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
#else
    std::atomic_ref<std::uint32_t>(generation_).notify_all();
#endif
  }

  alignas(std::atomic_ref<std::uint32_t>::required_alignment) std::uint32_t generation_ = 0;  // futex word
  std::atomic<int> arrived_{0};
  std::atomic<int> sleepers_{0};
};

// Each thread's share of a phase's work, adjusted from how long each thread's part took (any
// split gives the same results: each contact is computed on its own).
struct WorkShares {
  std::vector<double> share;    // [thread], summing to 1
  std::vector<double> seconds;  // [thread] time in the phase since the last update

  // Moves each share halfway towards what would have made the timed parts equally long; equal
  // shares for a new team.
  void update(int team) {
    const auto size = static_cast<std::size_t>(team);
    const double equal = 1.0 / static_cast<double>(team);
    if (share.size() != size) share.assign(size, equal);
    if (seconds.size() == size && std::all_of(seconds.begin(), seconds.end(), [](double x) { return x > 0.0; })) {
      // A thread's speed is its share over its time; the shares that equalise the times are
      // proportional to the speeds.
      double speed_sum = 0.0;
      for (std::size_t t = 0; t < size; ++t) speed_sum += share[t] / seconds[t];
      for (std::size_t t = 0; t < size; ++t) share[t] = 0.5 * share[t] + 0.5 * (share[t] / seconds[t]) / speed_sum;
      // Never so far from equal that one slow interval (a descheduled thread) starves a thread.
      double total = 0.0;
      for (double& x : share) total += (x = std::clamp(x, 0.5 * equal, 1.5 * equal));
      for (double& x : share) x /= total;
    }
    seconds.assign(size, 0.0);
  }
  void add_time(int t, std::chrono::steady_clock::time_point since) {
    if (static_cast<std::size_t>(t) < seconds.size())
      seconds[static_cast<std::size_t>(t)] += std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
  }
  // Where thread t's part of `count` items ends (the first begins at 0); equal parts before the
  // first update for this team.
  [[nodiscard]] std::size_t part_end(std::size_t count, int team, int t) const {
    if (t + 1 >= team) return count;
    if (share.size() != static_cast<std::size_t>(team)) return chunk(count, team, t).second;
    double end = 0.0;
    for (int u = 0; u <= t; ++u) end += share[static_cast<std::size_t>(u)];
    return std::min(count, static_cast<std::size_t>(end * static_cast<double>(count)));
  }
};

// A wall contact's force and torque on its particle, added to it after its pair forces.
struct WallApplied {
  std::uint32_t slot;  // particle
  Vec3 force, torque;
};

// A wall contact's force on its body (subtracted) and torque about the body's position (added).
struct BodyApplied {
  GeometryId geometry;
  Vec3 force, torque;
};

}  // namespace

struct Simulation::Impl {
  std::vector<std::optional<PairInteraction>> pair_table;  // [a * materials + b]
  std::vector<double> range_by_type;  // m, [type] how far the pair's model reaches, for the largest radius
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
  std::vector<double> pair_reach_sq;            // m^2, (ri + rj + the model's range)^2, fixed from rebuild to rebuild
  std::vector<double> pair_force, pair_torque_i, pair_torque_j;  // [3 pairs], this step, for gathered sides
  // Who sums particle k's pair forces: a thread that computes every slot touching k adds them
  // to k as it goes (`summing_thread[k]`); the others (`gathered`) are summed from the pair
  // arrays after barrier B. Both add in slot order, so results do not depend on which.
  std::vector<std::uint16_t> summing_thread;
  std::vector<std::vector<std::uint32_t>> summed_by_thread;  // [thread] the particles it sums
  std::vector<std::size_t> slot_chunk_end;  // [thread] end of its slots (the first begins at 0)
  // [thread] end of the particles whose rows begin in its slots: its part of the kicks and the
  // drift, so that it updates the particles whose forces it summed, in its own cache (with equal
  // counts instead, one thread's kicks took 1.45 times the other's: the particles between the
  // two boundaries moved between the cores' caches twice a step).
  std::vector<std::size_t> particle_chunk_end;
  // Each thread's share of the pair work and of the wall contacts, adjusted at each rebuild by
  // how long its part took since the last one.
  WorkShares pair_shares, wall_shares;
  std::vector<std::uint32_t> gathered;
  int summing_team = 0;  // team size the assignment is for; 0 before the first
  std::vector<Vec3> position_at_build;
  std::vector<double> radius_at_build;  // m: a radius changed between steps needs a new search
  std::vector<ParticleId> id_at_build;  // slot -> id when the list was built
  std::vector<std::uint32_t> old_slot_of_id;  // rebuild scratch: id -> slot in the old list
  std::vector<std::size_t> slot_order;       // rebuild scratch: new slot -> old slot
  bool rebuild_needed = true;
  // A rebuild in progress: the old list and its contacts (carried into the new one, then
  // released), the new list's blocks of rows, each thread's search state and error.
  std::vector<std::uint32_t> old_row_start, old_partner;
  std::vector<double> old_history;
  std::vector<std::uint8_t> old_active;
  std::vector<NeighbourList::RowBlock> row_blocks;
  std::vector<NeighbourList::SearchCursor> search_cursors;  // [thread]
  std::vector<std::exception_ptr> row_errors;               // [thread]
  std::atomic<std::size_t> row_block_next{0};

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
  InsertionOverlaps insertion_overlaps;

  std::vector<std::vector<Batch>> pair_batches;  // [thread][pair type]
  std::vector<std::vector<Batch>> wall_batches;  // [thread][pair type]
  std::vector<std::size_t> active_by_thread;
  std::size_t active_pairs = 0;
  std::vector<std::uint32_t> wall_order;       // this step's wall contacts by pair type, then contact
  std::vector<std::uint32_t> wall_type_start;  // [type] its first entry in wall_order (kept: no allocation a step)
  std::vector<WallApplied> wall_applied;       // [wall_order entry] on the particle, in that order
  std::vector<BodyApplied> body_applied;       // [wall_order entry] on the body
  bool forces_valid = false;

  // The step's parallel region (Simulation::advance): spinning at its barriers after parallel
  // phases, after the stepping thread's serial phase (sources, rebuilds), after its observers.
  SpinPolicy phase_spin, serial_spin, observer_spin;
  std::vector<double> worst_by_thread;  // largest squared displacement since the rebuild
  std::atomic<std::size_t> gather_next{0};  // next particle block of the force gather
  double range_radius = 0.0;  // m, the largest sphere radius the ranges were computed for
  // m, per material: the smallest radius the time step holds for (set at set-up, lowered for a
  // particle that joins later with a step that still holds); infinity for a material the run
  // has no particle of. A particle below it could need a shorter step.
  std::vector<double> step_radius;
  [[nodiscard]] bool stepped(std::size_t material) const { return std::isfinite(step_radius[material]); }

  // Asks every model how far it reaches for spheres up to `largest_radius` (R* <= R of the
  // larger sphere, and R* = R against a wall).
  void update_ranges(double largest_radius) {
    max_range = 0.0;
    range_by_type.assign(pair_table.size(), 0.0);
    for (std::size_t type = 0; type < pair_table.size(); ++type) {
      auto& entry = pair_table[type];
      if (!entry) continue;
      const double range = entry->model->interaction_range(largest_radius);
      if (!(range >= 0.0) || !std::isfinite(range))
        throw Error(fmt::format("contact model '{}' declares an invalid interaction range, {} m (for spheres up to radius {} m; it "
                                "must be a finite number >= 0)",
                                entry->model_name, range, largest_radius));
      max_range = std::max(max_range, range);
      range_by_type[type] = range;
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
  PairInteraction interaction{model, parameters, host_->create_contact_model(model, setup), 0};
  interaction.history_slots = interaction.model->history_slots();
  // Each contact carries that many doubles: a count in the thousands is a plugin's slip (it would
  // end in a bare bad_alloc at the first contacts, naming nothing).
  constexpr std::size_t most_history_slots = 256;
  if (interaction.history_slots > most_history_slots)
    throw Error(fmt::format("contact model '{}' asks for {} history slots per contact, more than the {} the core allows", model,
                            interaction.history_slots, most_history_slots));
  const std::size_t n = materials_.size();
  impl_->pair_table[material_pair(a, b, n)] = interaction;
  impl_->pair_table[material_pair(b, a, n)] = interaction;
}

GeometryId Simulation::add_geometry(GeometryBody body) {
  if (!body.shape) throw Error(fmt::format("geometry '{}' has no shape", body.name));
  if (body.dynamics && (!(body.dynamics->mass > 0.0) || (body.dynamics->free_rotation && !(body.dynamics->principal_inertia.array() > 0.0).all())))
    throw Error(fmt::format("geometry '{}': a moving body needs a positive mass (and positive inertia to rotate)", body.name));
  if (body.material >= materials_.size()) throw Error(fmt::format("geometry '{}': material id out of range", body.name));
  require_finite_body(body, time_);
  if (initialised_) {
    // Added during a run: every particle material of the run (those set up for, which
    // add_particle still takes) must have a model for this wall.
    for (std::size_t m = 0; m < materials_.size(); ++m)
      if (impl_->stepped(m) && !impl_->pair_table[material_pair(m, body.material, materials_.size())])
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

namespace {

// The time step and the contact search are sized by a source's declared radii: a radius of 0
// would step forever.
void require_valid_radii(const abi::ParticleSource& source, const std::string& name) {
  const double smallest = source.min_radius(), largest = source.max_radius();
  if (!(smallest > 0.0 && smallest <= largest && largest < std::numeric_limits<double>::infinity()))
    throw Error(fmt::format("{} declares radii from {} to {} m; they must satisfy 0 < min_radius <= max_radius < infinity", name,
                            smallest, largest));
}

}  // namespace

void Simulation::add_source(std::shared_ptr<abi::ParticleSource> source, MaterialId material) {
  if (!source) throw Error("add_source: null source");
  if (material >= materials_.size()) throw Error("add_source: material id out of range");
  if (initialised_) {
    require_valid_radii(*source, fmt::format("add_source: the particle source (material '{}')", materials_[material].name));
    require_can_join(material, source->min_radius(), "add_source");
  }
  impl_->sources.push_back({std::move(source), material});
}

void Simulation::require_can_join(MaterialId material, double smallest_radius, const char* what) {
  // The pair table holds a model only where one was set; a contact of another pair would read
  // an empty entry.
  std::vector<bool> meets(materials_.size(), false);
  meets[material] = true;
  for (MaterialId m : particles_.material) meets[m] = true;
  for (const auto& s : impl_->sources) meets[s.material] = true;
  for (const auto& g : geometry_) meets[g.material] = true;
  for (std::size_t m = 0; m < materials_.size(); ++m)
    if (meets[m] && !impl_->pair_table[material_pair(material, m, materials_.size())])
      throw Error(fmt::format("{}: no interaction is defined between materials '{}' and '{}'", what, materials_[material].name,
                              materials_[m].name));
  if (smallest_radius >= impl_->step_radius[material]) return;
  const double needed = time_step_needed(material, smallest_radius);
  if (!(time_step_ <= needed))
    throw Error(fmt::format("{}: {}; one of material '{}' and radius {} m needs a step of {} s or less: add it (or a source declaring it) "
                            "before set-up",
                            what, set_up_for(), materials_[material].name, smallest_radius, needed));
  impl_->step_radius[material] = smallest_radius;  // the step holds for it (a fixed step that short)
}

double Simulation::smallest_rayleigh_time() const {
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t m = 0; m < impl_->step_radius.size(); ++m)
    if (impl_->stepped(m)) smallest = std::min(smallest, rayleigh_time(materials_[m], impl_->step_radius[m]));
  return smallest;
}

double Simulation::time_step_needed(MaterialId material, double radius) const {
  if (material >= materials_.size())
    throw Error(fmt::format("time_step_needed: material id {} out of range ({} materials)", material, materials_.size()));
  if (!(radius > 0.0 && std::isfinite(radius)))
    throw Error(fmt::format("time_step_needed: radius must be positive and finite, got {}", radius));
  return step_limit(material, radius, nullptr);
}

double Simulation::step_limit(MaterialId material, double radius, std::string* limiting_model) const {
  // The Rayleigh fraction (unless the step is fixed), and no longer than any model of the
  // material allows.
  double needed = settings_.time_step ? std::numeric_limits<double>::infinity()
                                      : settings_.rayleigh_fraction * rayleigh_time(materials_[material], radius);
  if (limiting_model != nullptr) limiting_model->clear();
  const double mass = materials_[material].density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  for (std::size_t m = 0; m < materials_.size(); ++m)
    if (const auto& entry = impl_->pair_table[material_pair(material, m, materials_.size())]; entry) {
      const double critical = entry->model->critical_time_step(radius, mass);
      if (critical >= needed || std::isnan(needed)) continue;  // not std::min: a NaN stays, for the caller's test
      needed = critical;
      if (limiting_model != nullptr) *limiting_model = entry->model_name;
    }
  return needed;
}

std::string Simulation::set_up_for() const {
  std::string materials;
  for (std::size_t m = 0; m < materials_.size(); ++m)
    if (impl_->stepped(m))
      materials += fmt::format("{}'{}' of radius {} m and more", materials.empty() ? "" : ", ", materials_[m].name, impl_->step_radius[m]);
  return fmt::format("the time step ({} s) was fixed at set-up (initialise() or the first step) for particles of {}", time_step_, materials);
}

void Simulation::require_set_up_for_particles(bool finite_state) const {
  const ParticleStore& p = particles_;
  p.require_consistent();
  // The first particle that has blown up, reported after the set-up checks: a radius changed
  // through particles() is the cause to name when it also made the particle blow up.
  std::size_t blown_up = p.size();
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (finite_state && blown_up == p.size() && non_finite_state(p, k) != nullptr) blown_up = k;
    const MaterialId material = p.material[k];
    if (material >= materials_.size())
      throw Error(fmt::format("particle {} at t = {} s has material id {}, out of range: changed through particles()", p.id[k], time_,
                              material));
    if (!(p.radius[k] >= impl_->step_radius[material] && std::isfinite(p.radius[k])))
      throw Error(fmt::format("particle {} at t = {} s has radius {} m and material '{}', changed through particles(); {}", p.id[k], time_,
                              p.radius[k], materials_[material].name, set_up_for()));
    if (!(p.mass[k] > 0.0 && std::isfinite(p.mass[k]) && p.inertia[k] > 0.0 && std::isfinite(p.inertia[k])))
      throw Error(fmt::format("particle {} at t = {} s has mass {} kg and moment of inertia {} kg m^2, changed through particles(): both "
                              "must be positive and finite",
                              p.id[k], time_, p.mass[k], p.inertia[k]));
  }
  if (blown_up < p.size()) require_finite_particle(p, blown_up, steps_, time_, time_step_);
}

void Simulation::require_set_up_for_bodies() const {
  for (const GeometryBody& body : geometry_) {
    if (!body.shape || body.material >= materials_.size())
      throw Error(fmt::format("geometry '{}' at t = {} s has no shape or a material id out of range: changed through geometry()", body.name,
                              time_));
    require_finite_body(body, time_);
    for (std::size_t m = 0; m < materials_.size(); ++m)
      if (impl_->stepped(m) && !impl_->pair_table[material_pair(m, body.material, materials_.size())])
        throw Error(fmt::format("geometry '{}' at t = {} s: no interaction is defined between materials '{}' and '{}' (its material was "
                                "changed through geometry())",
                                body.name, time_, materials_[m].name, materials_[body.material].name));
  }
}

std::string Simulation::source_name(std::size_t k) const {
  return fmt::format("particle source {} (material '{}')", k, materials_[impl_->sources[k].material].name);
}

void Simulation::check_emitted(std::size_t k, std::size_t made) const {
  const auto& fresh = impl_->fresh;
  if (made > fresh.size())
    throw Error(fmt::format("{} reports {} new particles at t = {} s, more than the {} it was given room for", source_name(k), made,
                            time_, fresh.size()));
  const abi::ParticleSource& source = *impl_->sources[k].source;
  for (std::size_t j = 0; j < made; ++j) {
    const abi::NewParticle& f = fresh[j];
    const Vec3 position(f.position[0], f.position[1], f.position[2]), velocity(f.velocity[0], f.velocity[1], f.velocity[2]);
    // The time step and the contact search were sized for the declared radii.
    if (!(f.radius >= source.min_radius() && f.radius <= source.max_radius()) || !position.allFinite() || !velocity.allFinite())
      throw Error(fmt::format("{} made particle {} of {} at t = {} s with radius {} m (declared {} to {} m), position ({}, {}, {}) m, "
                              "velocity ({}, {}, {}) m/s: radius out of range or a value not finite",
                              source_name(k), j, made, time_, f.radius, source.min_radius(), source.max_radius(), position.x(),
                              position.y(), position.z(), velocity.x(), velocity.y(), velocity.z()));
  }
}

const InsertionOverlaps& Simulation::insertion_overlaps() const { return impl_->insertion_overlaps; }

std::string InsertionOverlaps::summary() const {
  if (particles == 0) return {};
  return fmt::format("{} particles were created overlapping geometry by more than a tenth of their radius (the first: {})", particles,
                     first);
}

void Simulation::count_insertion_overlap(std::size_t slot) {
  const ParticleStore& p = particles_;
  auto& scratch = impl_->surface_scratch.front();
  for (const GeometryBody& body : geometry_) {
    const Vec3 local = body.orientation.conjugate() * (p.position[slot] - body.position);
    const std::size_t count = find_surface_contacts(*body.shape, local, p.radius[slot], 0.0, scratch);
    double deepest = 0.0;
    for (std::size_t e = 0; e < count; ++e) deepest = std::max(deepest, scratch[e].overlap);
    if (!(deepest > 0.1 * p.radius[slot])) continue;
    auto& overlaps = impl_->insertion_overlaps;
    if (overlaps.particles++ == 0)
      overlaps.first = fmt::format("particle {} (radius {} m) at ({}, {}, {}) m, {:.3g} m into '{}'", p.id[slot], p.radius[slot],
                                   p.position[slot].x(), p.position[slot].y(), p.position[slot].z(), deepest, body.name);
    return;
  }
}

bool Simulation::sources_finished() const {
  return std::all_of(impl_->sources.begin(), impl_->sources.end(), [](const Source& s) { return s.source->finished(); });
}

std::size_t Simulation::add_particle(const Vec3& position, double radius, MaterialId material, const Vec3& velocity) {
  if (material >= materials_.size()) throw Error("add_particle: material id out of range");
  if (!(radius > 0.0 && std::isfinite(radius))) throw Error(fmt::format("add_particle: radius must be positive and finite, got {}", radius));
  if (!position.allFinite() || !velocity.allFinite())
    throw Error(fmt::format("add_particle: position ({}, {}, {}) m and velocity ({}, {}, {}) m/s must be finite", position.x(), position.y(),
                            position.z(), velocity.x(), velocity.y(), velocity.z()));
  if (initialised_) require_can_join(material, radius, "add_particle");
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
  for (std::size_t k = 0; k < impl.sources.size(); ++k) {
    const Source& s = impl.sources[k];
    require_valid_radii(*s.source, source_name(k));
    const double smallest = s.source->min_radius(), largest = s.source->max_radius();
    min_radius = std::min(min_radius, smallest);
    max_radius = std::max(max_radius, largest);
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
      if (meets && !impl.pair_table[material_pair(a, b, n)])
        throw Error(fmt::format("no interaction is defined between materials '{}' and '{}'", materials_[a].name, materials_[b].name));
    }
  }

  impl.history_stride = 1;
  impl.update_ranges(max_radius);
  for (auto& entry : impl.pair_table)
    if (entry) impl.history_stride = std::max(impl.history_stride, entry->history_slots);
  // The step is the caller's fixed one or the Rayleigh fraction's, no longer than any model
  // allows: the shortest any particle material needs at the smallest radius (time_step_needed's
  // rule, which later particles are held to).
  if (settings_.time_step && !(*settings_.time_step > 0.0)) throw Error("time_step must be positive");
  time_step_ = settings_.time_step.value_or(std::numeric_limits<double>::infinity());
  std::string limiting_model;  // the contact model whose critical time step sets the step, if one does
  for (std::size_t a = 0; a < n; ++a) {
    if (!particle_material[a]) continue;
    std::string model;
    const double needed = step_limit(a, min_radius, &model);
    if (needed >= time_step_ || std::isnan(time_step_)) continue;  // a NaN stays, for the test below
    time_step_ = needed, limiting_model = model;
  }
  // A step of 0 or NaN would never reach an end time; one from a model is checked here.
  const bool usable = time_step_ > 0.0 && time_step_ < std::numeric_limits<double>::infinity();
  if (!usable && !limiting_model.empty())
    throw Error(fmt::format("contact model '{}' gives a critical time step of {} s; it must be positive and finite", limiting_model,
                            time_step_));
  if (!usable) throw Error(fmt::format("the time step is {} s; it must be positive and finite", time_step_));
  // Settings that would be read in silence: a negative or NaN skin as "the default", threads
  // below 1 as one, an inverted domain as "remove every particle".
  if (!(settings_.skin >= 0.0 && std::isfinite(settings_.skin)))
    throw Error(fmt::format("skin must be >= 0 and finite (0: a tenth of the smallest diameter), got {} m", settings_.skin));
  if (settings_.threads < 1) throw Error(fmt::format("threads must be at least 1, got {}", settings_.threads));
  if (!settings_.gravity.allFinite())
    throw Error(fmt::format("gravity must be finite, got ({}, {}, {}) m/s^2", settings_.gravity.x(), settings_.gravity.y(), settings_.gravity.z()));
  if (const auto& domain = settings_.domain) {
    const auto& [lower, upper] = *domain;
    if (!(lower.allFinite() && upper.allFinite() && (lower.array() < upper.array()).all()))
      throw Error(fmt::format("domain: the upper corner ({}, {}, {}) m must exceed the lower ({}, {}, {}) m in every direction, both finite",
                              upper.x(), upper.y(), upper.z(), lower.x(), lower.y(), lower.z()));
  }
  impl.skin = settings_.skin > 0.0 ? settings_.skin : 0.2 * min_radius;
  impl.threads = settings_.threads;
  impl.pair_batches.assign(static_cast<std::size_t>(impl.threads), std::vector<Batch>(impl.pair_table.size()));
  impl.wall_batches.assign(static_cast<std::size_t>(impl.threads), std::vector<Batch>(impl.pair_table.size()));
  impl.active_by_thread.assign(static_cast<std::size_t>(impl.threads), 0);
  impl.detected_by_thread.assign(static_cast<std::size_t>(impl.threads), {});
  impl.surface_scratch.assign(static_cast<std::size_t>(impl.threads), std::vector<abi::SurfaceContact>(8));
  impl.worst_by_thread.assign(static_cast<std::size_t>(impl.threads), 0.0);
  impl.search_cursors.assign(static_cast<std::size_t>(impl.threads), {});
  impl.row_errors.assign(static_cast<std::size_t>(impl.threads), nullptr);
  for (SpinPolicy* spin : {&impl.phase_spin, &impl.serial_spin, &impl.observer_spin}) {
    spin->limit_ns = spin_limit_ns();
    spin->budget_ns.store(std::max<std::int64_t>(spin->limit_ns, 0), std::memory_order_relaxed);
  }
  impl.step_radius.assign(n, std::numeric_limits<double>::infinity());
  for (std::size_t a = 0; a < n; ++a)
    if (particle_material[a]) impl.step_radius[a] = min_radius;
  initialised_ = true;
  for (auto& observer : impl.observers) observer->on_start(*this);
}

namespace {

double effective(double a, double b) { return a * b / (a + b); }

}  // namespace

void Simulation::step() { step(1); }

void Simulation::step(std::uint64_t count) {
  initialise();
  advance(count, nullptr);
}

// Advances `steps` steps inside ONE OpenMP parallel region, calling the observers after each.
// Per step the team meets at four barriers of its own (StepBarrier), five when a source is
// active, nine when the neighbour list is rebuilt, and two more between steps with observers:
//   1  each thread, on its own contiguous range of particles: the wall forces of the last
//      force computation, the second half kick of the previous step (when there was one), the
//      first half kick, the drift and its largest displacement since the last rebuild; the
//      stepping thread kicks and moves the bodies and advances the clock.        -> barrier A
//   S  only when needed: the stepping thread lets the sources emit and, when the list is due,
//      bins the particles for it.                                                 -> barrier S
//   R  only on a rebuild: the team builds the new list's rows, blocks taken in turn -> barrier R;
//      the stepping thread joins them                                             -> barrier R2;
//      the team carries the contacts over, a range of particles each              -> barrier R3;
//      the stepping thread decides who sums what while the last thread finds the
//      bodies' candidate particles                                                -> barrier R4
//   2  pair forces over a range of slots, added at once to the particles all of whose slots
//      are in the range (on one thread: nearly all); wall contact detection over a range of
//      each body's candidates.                                                    -> barrier B
//   3  the stepping thread merges the detected wall contacts while the others gather the
//      other particles' pair forces over blocks taken in turn                     -> barrier W;
//      the team computes the wall contacts, a contiguous part each, and gathers what is left
//                                                                                 -> barrier C;
//      the stepping thread sums the bodies' wall forces.
//   with observers, before the next step: wall forces and second half kick (as at the end)
//                                                      -> barrier K, observers -> barrier O
// After the last step each thread adds the wall forces and the second half kick for its
// particles, and the region ends. Fusing phases changes no arithmetic: each particle gets the
// same operations in the same order as with one loop (and one parallel region) per phase, each
// half kick its own addition, and every particle's pair forces are added in slot order, summed
// as computed or gathered; so results are the same bit for bit for any number of threads.
// The stepping thread (the caller, thread 0) runs the sources, rebuilds and observers.
void Simulation::advance(std::uint64_t steps, double* particle_steps) {
  if (steps == 0) return;
  // What the caller changed through particles() and geometry() since the last step.
  require_set_up_for_particles(false);
  require_set_up_for_bodies();
  auto& impl = *impl_;
  auto& p = particles_;
  // A radius changed through particles() since the last search reaches other partners (a
  // larger one, also further: the rebuild widens the contact ranges for it).
  if (!impl.rebuild_needed && impl.radius_at_build != p.radius) impl.rebuild_needed = true;
  const double dt = time_step_;
  const double half_dt = 0.5 * dt;
  Vec3 gravity = settings_.gravity;  // as the step reads it; observers may change it between steps
  const std::size_t stride = impl.history_stride;
  const std::size_t n_materials = materials_.size();
  [[maybe_unused]] const int threads = impl.threads;  // read by the OpenMP pragma only
  const double limit_sq = 0.25 * impl.skin * impl.skin;

  // The material pair (pair_table index) of particle k's contacts with a body.
  auto wall_type = [&](std::size_t k, const GeometryBody& body) -> std::size_t { return material_pair(p.material[k], body.material, n_materials); };
  // Thread t's particles in the step's per-particle loops (equal parts until a list exists).
  auto particle_range = [&](int team, int t) -> std::pair<std::size_t, std::size_t> {
    const auto& ends = impl.particle_chunk_end;
    if (ends.size() != static_cast<std::size_t>(team) || ends.back() != p.size()) return chunk(p.size(), team, t);
    return {t == 0 ? 0 : ends[static_cast<std::size_t>(t) - 1], ends[static_cast<std::size_t>(t)]};
  };
  // Reach (m) of a body's contacts with particles: the largest sphere plus the model's range.
  auto body_reach = [&](const GeometryBody& body, std::size_t k) { return p.radius[k] + impl.range_by_type[wall_type(k, body)]; };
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

  // Which thread sums each particle's pair forces, for a team of `team`: the one whose chunk of
  // slots holds every slot touching the particle, else the gather. A thread adds its contacts
  // in slot order only when they all go through one batch type: one particle material.
  auto assign_summing = [&](int team) {
    const auto& list = impl.neighbours;
    const std::size_t n = list.row_start.empty() ? 0 : list.row_start.size() - 1;
    const auto gathered = static_cast<std::uint16_t>(team);
    impl.summing_thread.assign(n, gathered);
    impl.summed_by_thread.assign(static_cast<std::size_t>(team), {});
    impl.gathered.clear();
    impl.summing_team = team;
    const bool one_material = n == p.size() && team <= std::numeric_limits<std::uint16_t>::max() &&
                              std::all_of(p.material.begin(), p.material.end(), [&](MaterialId m) { return m == p.material.front(); });
    // Each thread's slots end where it has its share of the work: a pair in contact (its
    // history carried over) costs several times one only tested for distance, and where
    // particles are still arriving contacts cluster in part of the slots.
    constexpr std::uint64_t contact_cost = 6;
    const std::size_t pairs = list.pair_count();
    std::uint64_t total = 0;
    for (std::size_t s = 0; s < pairs; ++s) total += 1 + contact_cost * impl.pair_active[s];
    impl.pair_shares.update(team);
    impl.wall_shares.update(team);
    auto& chunk_end = impl.slot_chunk_end;
    chunk_end.assign(static_cast<std::size_t>(team), pairs);
    std::uint64_t done = 0;
    for (std::size_t s = 0, t = 0; s < pairs && t + 1 < chunk_end.size(); ++s) {
      done += 1 + contact_cost * impl.pair_active[s];
      while (t + 1 < chunk_end.size() && done >= impl.pair_shares.part_end(total, team, static_cast<int>(t))) chunk_end[t++] = s + 1;
    }
    impl.particle_chunk_end.assign(chunk_end.size(), n);
    for (std::size_t t = 0; n > 0 && t + 1 < chunk_end.size(); ++t)
      impl.particle_chunk_end[t] =
          static_cast<std::size_t>(std::lower_bound(list.row_start.begin(), list.row_start.end() - 1, chunk_end[t]) - list.row_start.begin());
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t row_begin = list.row_start[k], row_end = list.row_start[k + 1];
      const std::uint32_t in_begin = impl.incoming_start[k], in_end = impl.incoming_start[k + 1];
      if (one_material && (row_begin < row_end || in_begin < in_end)) {
        std::size_t lowest = std::numeric_limits<std::size_t>::max(), highest = 0;
        if (row_begin < row_end) lowest = row_begin, highest = row_end - 1;
        if (in_begin < in_end)  // incoming slots are ascending
          lowest = std::min<std::size_t>(lowest, impl.incoming_slot[in_begin]), highest = std::max<std::size_t>(highest, impl.incoming_slot[in_end - 1]);
        const auto t = static_cast<std::size_t>(std::upper_bound(chunk_end.begin(), chunk_end.end(), lowest) - chunk_end.begin());
        if (highest < chunk_end[t]) {
          impl.summing_thread[k] = static_cast<std::uint16_t>(t);
          impl.summed_by_thread[t].push_back(static_cast<std::uint32_t>(k));
          continue;
        }
      }
      impl.gathered.push_back(static_cast<std::uint32_t>(k));
    }
  };

  // A rebuild in three parts: begin_rebuild (the stepping thread) keeps the old list, removes
  // the particles that left, sorts the slots and bins them; build_row_blocks (any threads,
  // blocks taken in turn) fills the new list's rows; finish_rebuild (the stepping thread) joins
  // them and carries the contacts over.
  auto begin_rebuild = [&] {
    // Before anything changes: radii or materials changed through particles() by an observer,
    // and a particle blown to infinity or NaN, which would be binned out of any grid (or dropped
    // as out of the domain): stop the run instead.
    require_set_up_for_particles(true);
    // The old list, to carry its contacts' history into the new one by the particles' ids.
    // Only the rows move: the grid keeps its arrays for the new binning.
    std::swap(impl.old_row_start, impl.neighbours.row_start);
    std::swap(impl.old_partner, impl.neighbours.partner);
    std::swap(impl.old_history, impl.pair_history);
    std::swap(impl.old_active, impl.pair_active);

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
    if (settings_.sort_particles && p.size() > 1) {
      // Slots along the cell grid: a particle's partners then lie near it in memory.
      impl.neighbours.cell_order(p.position, p.radius, impl.max_range + impl.skin, impl.slot_order);
      if (!std::is_sorted(impl.slot_order.begin(), impl.slot_order.end())) p.permute(impl.slot_order);
    }
    impl.row_blocks.resize(impl.neighbours.prepare(p.position, p.radius, impl.max_range + impl.skin));
    impl.row_block_next.store(0, std::memory_order_relaxed);
  };
  auto build_row_blocks = [&](int t) {
    auto& cursor = impl.search_cursors[static_cast<std::size_t>(t)];
    const std::size_t blocks = impl.row_blocks.size();
    for (std::size_t b = impl.row_block_next.fetch_add(1, std::memory_order_relaxed); b < blocks;
         b = impl.row_block_next.fetch_add(1, std::memory_order_relaxed))
      impl.neighbours.build_rows(b, p.position, p.radius, impl.max_range + impl.skin, &p.id, cursor, impl.row_blocks[b]);
  };
  // finish_rebuild in three parts: join_rebuild (the stepping thread) joins the rows and sizes
  // the pair arrays; carry_contacts (every thread, a range of particles) carries the contacts
  // over; then, at once, the stepping thread decides who sums what (end_rebuild) and the last
  // thread of the team finds the bodies' candidates (find_wall_candidates).
  auto join_rebuild = [&] {
    impl.neighbours.join(impl.row_blocks);
    const auto& list = impl.neighbours;
    const std::size_t pairs = list.pair_count(), n = p.size();
    detail::assign_with_headroom(impl.pair_history, pairs * stride, 0.0);
    detail::assign_with_headroom(impl.pair_active, pairs, std::uint8_t{0});
    // Read by the gather only for slots in range this step, which the step's flush has written.
    for (auto* pair_vector : {&impl.pair_force, &impl.pair_torque_i, &impl.pair_torque_j}) {
      detail::reserve_with_headroom(*pair_vector, 3 * pairs);
      pair_vector->resize(3 * pairs);
    }
    detail::reserve_with_headroom(impl.pair_row, pairs);
    impl.pair_row.resize(pairs);
    detail::reserve_with_headroom(impl.pair_reach_sq, pairs);
    impl.pair_reach_sq.resize(pairs);
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t s = list.row_start[i]; s < list.row_start[i + 1]; ++s) {
        const std::size_t j = list.partner[s];
        const double reach = p.radius[i] + p.radius[j] + impl.range_by_type[material_pair(p.material[i], p.material[j], n_materials)];
        impl.pair_row[s] = static_cast<std::uint32_t>(i);
        impl.pair_reach_sq[s] = reach * reach;
      }
    // The transpose, so each particle gathers its forces itself, in a fixed order.
    detail::reserve_with_headroom(impl.incoming_slot, pairs);
    group_by_key(pairs, n, [&](std::size_t s) { return list.partner[s]; }, impl.incoming_start, impl.incoming_slot);
    if (!impl.old_active.empty()) {
      auto& old_slot = impl.old_slot_of_id;
      old_slot.assign(p.next_id(), absent_slot);
      for (std::size_t k = 0; k < impl.id_at_build.size(); ++k) old_slot[impl.id_at_build[k]] = static_cast<std::uint32_t>(k);
    }
  };
  // A new pair (i, j) continues an old contact when both particles were in the old list and
  // were partners there: in the row of the same (lower-id) particle, as the list orders
  // pairs by id (rows sorted by partner: a short search in the old row).
  auto carry_contacts = [&](int t, int team) {
    if (impl.old_active.empty()) return;
    const std::vector<std::uint32_t>& old_row_start = impl.old_row_start;
    const std::vector<std::uint32_t>& old_partner = impl.old_partner;
    const std::vector<double>& old_history = impl.old_history;
    const std::vector<std::uint8_t>& old_active = impl.old_active;
    const auto& old_slot = impl.old_slot_of_id;
    const auto& list = impl.neighbours;
    const auto [begin, end] = chunk(p.size(), team, t);
    for (std::size_t i = begin; i < end; ++i) {
      const std::uint32_t oi = old_slot[p.id[i]];
      if (oi == absent_slot) continue;
      for (std::uint32_t s = list.row_start[i]; s < list.row_start[i + 1]; ++s) {
        const std::uint32_t oj = old_slot[p.id[list.partner[s]]];
        if (oj == absent_slot) continue;
        const auto row_begin = old_partner.begin() + old_row_start[oi], row_end = old_partner.begin() + old_row_start[oi + 1];
        const auto found = std::lower_bound(row_begin, row_end, oj);
        if (found == row_end || *found != oj) continue;
        const auto old = static_cast<std::size_t>(found - old_partner.begin());
        if (old_active[old] == 0) continue;
        std::copy_n(old_history.data() + old * stride, stride, impl.pair_history.data() + s * stride);
        impl.pair_active[s] = 1;
      }
    }
  };
  // Geometry candidates: particles that can touch a body before the next rebuild.
  auto find_wall_candidates = [&] {
    const std::size_t n = p.size();
    impl.wall_candidates.resize(geometry_.size());
    impl.pose_at_build.clear();
    for (GeometryId g = 0; g < geometry_.size(); ++g) {
      const GeometryBody& body = geometry_[g];
      impl.pose_at_build.emplace_back(body.position, body.orientation);
      auto& candidates = impl.wall_candidates[g];
      candidates.clear();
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
      // In particle-id order: each step's detected contacts then come out in key order (body,
      // particle, element) and need no sort (the spatial sort leaves ids out of slot order).
      std::sort(candidates.begin(), candidates.end(), [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; });
    }
    impl.position_at_build = p.position;
    impl.radius_at_build = p.radius;
  };
  auto end_rebuild = [&](int team) {
    impl.id_at_build = p.id;
    impl.rebuild_needed = false;
    ++rebuilds_;
    // The old list's arrays are kept for the next rebuild's new list: the peak is the same (both
    // lists live during a rebuild), and reused memory is not faulted in page by page again.
    assign_summing(team);
  };
  // The whole rebuild on the stepping thread.
  auto rebuild = [&](int team) {
    begin_rebuild();
    build_row_blocks(0);
    join_rebuild();
    carry_contacts(0, 1);
    find_wall_candidates();
    end_rebuild(team);
  };

  // Bounded bodies move a point of theirs at most |dx| + |dtheta| * (their extent).
  auto bodies_moved = [&] {
    for (GeometryId g = 0; g < geometry_.size(); ++g) {
      const GeometryBody& body = geometry_[g];
      if (!body_moves(body) || !bounded(body)) continue;
      double lower[3], upper[3];
      body.shape->bounds(lower, upper);
      const double extent = std::max(Vec3(lower[0], lower[1], lower[2]).norm(), Vec3(upper[0], upper[1], upper[2]).norm());
      const auto& [position, orientation] = impl.pose_at_build[g];
      const double moved = (body.position - position).norm() + body.orientation.angularDistance(orientation) * extent;
      if (moved > 0.5 * impl.skin) return true;
    }
    return false;
  };

  // The particles' displacement since the last rebuild, on their current positions: the test
  // of the step's first force computation (later steps measure it during the drift).
  auto maybe_rebuild = [&](int team) {
    if (!impl.rebuild_needed) {
      const std::size_t n = p.size();
      double worst = 0.0;
      if (impl.position_at_build.size() != n) worst = std::numeric_limits<double>::infinity();
      else
        for (std::size_t k = 0; k < n; ++k) worst = larger_or_nan(worst, (p.position[k] - impl.position_at_build[k]).squaredNorm());
      impl.rebuild_needed = !(worst <= limit_sq) || bodies_moved();
    }
    if (impl.rebuild_needed) rebuild(team);
  };

  // Pair slots and wall candidates of thread t of `team` (phase 2, before barrier B).
  auto pair_forces_and_detection = [&](int t, int team) {
    const auto& list = impl.neighbours;
    // Each contact is computed on its own, so the result does not depend on the split.
    const std::size_t first = t == 0 ? 0 : impl.slot_chunk_end[static_cast<std::size_t>(t) - 1];
    const std::size_t last = impl.slot_chunk_end[static_cast<std::size_t>(t)];
    auto& batches = impl.pair_batches[static_cast<std::size_t>(t)];
    // Batches hold a few hundred contacts: computed and scattered while their buffers are still
    // in cache, and memory that does not grow with the scene.
    const std::size_t capacity = std::min<std::size_t>(last - first, pair_batch_capacity);
    for (auto& batch : batches) batch.prepare(capacity, stride);
    const auto me = static_cast<std::uint16_t>(t);
    for (const std::uint32_t k : impl.summed_by_thread[static_cast<std::size_t>(t)]) {
      p.force[k] = p.mass[k] * gravity;
      p.torque[k].setZero();
    }
    std::size_t active = 0;
    // A contact's force and torques go to the particles this thread sums, and to the pair
    // arrays for the gather's.
    auto flush = [&](std::size_t type) {
      Batch& batch = batches[type];
      batch.compute(*impl.pair_table[type]->model, dt, stride);
      for (std::size_t c = 0; c < batch.count; ++c) {
        const std::size_t s = batch.contact[c];
        const std::size_t i = impl.pair_row[s], j = list.partner[s];
        copy_history(batch.history.data() + c * stride, stride, impl.pair_history.data() + s * stride);
        const Vec3 f = Batch::vector(batch.force, c);
        const Vec3 moment = Batch::vector(batch.normal, c).cross(f);
        const Vec3 torque_i = Batch::vector(batch.torque_i, c) - batch.arm_i[c] * moment;
        const Vec3 torque_j = Batch::vector(batch.torque_j, c) - batch.arm_j[c] * moment;
        const bool sums_i = impl.summing_thread[i] == me, sums_j = impl.summing_thread[j] == me;
        if (sums_i) p.force[i] += f, p.torque[i] += torque_i;
        else Batch::put(impl.pair_torque_i, s, torque_i);
        if (sums_j) p.force[j] -= f, p.torque[j] += torque_j;
        else Batch::put(impl.pair_torque_j, s, torque_j);
        if (!(sums_i && sums_j)) Batch::put(impl.pair_force, s, f);
        if (f.squaredNorm() > 0.0 || batch.overlap[c] > 0.0) ++active;
      }
      batch.count = 0;
    };
    // Raw arrays: the compiler keeps them in registers across the batch writes.
    const std::uint32_t* row = impl.pair_row.data();
    const std::uint32_t* partner = list.partner.data();
    const Vec3* position = p.position.data();
    const double* radius = p.radius.data();
    const MaterialId* material = p.material.data();
    const double* reach_sq = impl.pair_reach_sq.data();
    std::uint8_t* active_flag = impl.pair_active.data();
    // Two passes over each block of slots: the range test, whose outcome a branch would guess
    // wrong about half the time, only appends the slot to a list (branch-free); then the slots in
    // range, in slot order, become contacts.
    constexpr std::size_t slot_block = 512;
    std::array<std::uint32_t, slot_block> in_range;
    for (std::size_t block_begin = first; block_begin < last; block_begin += slot_block) {
      const std::size_t block_end = std::min(last, block_begin + slot_block);
      std::size_t count = 0;
      for (std::size_t s = block_begin; s < block_end; ++s) {
        const std::size_t i = row[s], j = partner[s];
        const bool within = (position[i] - position[j]).squaredNorm() < reach_sq[s];
        in_range[count] = static_cast<std::uint32_t>(s);
        count += static_cast<std::size_t>(within);
        // The contact ended (rare, so a branch that is almost never taken): forget it. Its
        // pair arrays are not read again until it is in range and written anew.
        if ((static_cast<unsigned>(!within) & static_cast<unsigned>(active_flag[s])) != 0U) {
          std::fill_n(impl.pair_history.data() + s * stride, stride, 0.0);
          active_flag[s] = 0;
        }
      }
      for (std::size_t u = 0; u < count; ++u) {
        const std::size_t s = in_range[u];
        const std::size_t i = row[s], j = partner[s];
        const std::size_t type = material_pair(material[i], material[j], n_materials);
        active_flag[s] = 1;
        const Vec3 offset = position[i] - position[j];
        const double distance = std::sqrt(offset.squaredNorm());
        const Vec3 normal = distance > 0.0 ? Vec3(offset * (1.0 / distance)) : Vec3::UnitZ();
        const double overlap = radius[i] + radius[j] - distance;
        const double arm_i = radius[i] - 0.5 * overlap, arm_j = radius[j] - 0.5 * overlap;
        const Vec3 relative = p.velocity[i] - p.velocity[j] - (arm_i * p.angular_velocity[i] + arm_j * p.angular_velocity[j]).cross(normal);
        batches[type].add(static_cast<std::uint32_t>(s), overlap, normal, relative, p.angular_velocity[i], p.angular_velocity[j],
                          radius[i], radius[j], effective(radius[i], radius[j]), effective(p.mass[i], p.mass[j]), arm_i, arm_j,
                          impl.pair_history.data() + s * stride, stride);
        if (batches[type].count == capacity) flush(type);
      }
    }
    for (std::size_t type = 0; type < batches.size(); ++type)
      if (batches[type].count > 0) flush(type);
    impl.active_by_thread[static_cast<std::size_t>(t)] = active;

    // Geometry: detect this step's contacts among each body's candidates.
    auto& found_by_body = impl.detected_by_thread[static_cast<std::size_t>(t)];
    found_by_body.resize(geometry_.size());
    auto& found = impl.surface_scratch[static_cast<std::size_t>(t)];
    for (GeometryId g = 0; g < geometry_.size(); ++g) {
      const GeometryBody& body = geometry_[g];
      const auto& candidates = impl.wall_candidates[g];
      const Eigen::Matrix3d to_local = body.orientation.conjugate().toRotationMatrix();
      const auto [c_begin, c_end] = chunk(candidates.size(), team, t);
      auto& found_here = found_by_body[g];
      found_here.clear();
      for (std::size_t c = c_begin; c < c_end; ++c) {
        const std::size_t k = candidates[c];
        const Vec3 local = to_local * (p.position[k] - body.position);
        const double range = impl.range_by_type[wall_type(k, body)];
        const std::size_t count = find_surface_contacts(*body.shape, local, p.radius[k], range, found);
        for (std::size_t e = 0; e < count; ++e)
          found_here.push_back({{g, p.id[k], found[e].element, static_cast<std::uint32_t>(k)}, found[e]});
      }
    }
  };

  // The particles no thread summed while computing (impl.gathered[begin, end)) sum their pair
  // forces from the pair arrays, in slot order as a summing thread does (phase 3): the incoming
  // slots before the particle's own row, the row, the incoming slots after it.
  auto gather = [&](std::size_t begin, std::size_t end) {
    const auto& list = impl.neighbours;
    for (std::size_t u = begin; u < end; ++u) {
      const std::uint32_t i = impl.gathered[u];
      Vec3 force = p.mass[i] * gravity, torque = Vec3::Zero();
      std::uint32_t in = impl.incoming_start[i];
      const std::uint32_t in_end = impl.incoming_start[i + 1];
      auto add_incoming_before = [&](std::uint32_t limit) {
        for (; in < in_end && impl.incoming_slot[in] < limit; ++in) {
          const std::uint32_t s = impl.incoming_slot[in];
          if (impl.pair_active[s] == 0) continue;
          force -= Batch::vector(impl.pair_force, s);
          torque += Batch::vector(impl.pair_torque_j, s);
        }
      };
      add_incoming_before(list.row_start[i]);
      for (std::uint32_t s = list.row_start[i]; s < list.row_start[i + 1]; ++s) {
        if (impl.pair_active[s] == 0) continue;
        force += Batch::vector(impl.pair_force, s);
        torque += Batch::vector(impl.pair_torque_i, s);
      }
      add_incoming_before(std::numeric_limits<std::uint32_t>::max());
      p.force[i] = force;
      p.torque[i] = torque;
    }
  };

  // The wall contacts of this step (phase 3, beside the gather), in two parts. wall_merge (the
  // stepping thread) joins the threads' detected contacts in (body, particle, element) order,
  // carries their history over and orders them by material pair, then contact: the order in
  // which their forces are added to the particles (in phase 1, or at the end) and to the bodies.
  // wall_compute (every thread, a contiguous part of that order) computes them; each contact is
  // computed on its own, so the split changes no result.
  auto wall_merge = [&](int team) {
    impl.active_pairs = 0;
    for (std::size_t u = 0; u < static_cast<std::size_t>(team); ++u) impl.active_pairs += impl.active_by_thread[u];

    auto& detected = impl.detected;
    detected.clear();
    for (GeometryId g = 0; g < geometry_.size(); ++g)
      for (std::size_t u = 0; u < static_cast<std::size_t>(team); ++u) {
        const auto& by_body = impl.detected_by_thread[u][g];
        detected.insert(detected.end(), by_body.begin(), by_body.end());
      }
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
    impl.to_world.clear();
    for (const auto& body : geometry_) impl.to_world.push_back(body.orientation.toRotationMatrix());
    // By pair type, contacts ascending within each.
    group_by_key(
        detected.size(), impl.pair_table.size(),
        [&](std::size_t c) { return wall_type(detected[c].key.slot, geometry_[detected[c].key.geometry]); },
        impl.wall_type_start, impl.wall_order);
    impl.wall_applied.resize(detected.size());
    impl.body_applied.resize(detected.size());
    impl.forces_valid = true;
  };
  auto wall_compute = [&](int t, int team) {
    const auto& detected = impl.detected;
    const auto& order = impl.wall_order;
    const std::size_t begin = t == 0 ? 0 : impl.wall_shares.part_end(order.size(), team, t - 1);
    const std::size_t end = impl.wall_shares.part_end(order.size(), team, t);
    auto& batches = impl.wall_batches[static_cast<std::size_t>(t)];
    const std::size_t capacity = std::min<std::size_t>(end - begin, pair_batch_capacity);
    for (auto& batch : batches) batch.prepare(capacity, stride);
    auto flush = [&](std::size_t type) {
      Batch& batch = batches[type];
      batch.compute(*impl.pair_table[type]->model, dt, stride);
      for (std::size_t b = 0; b < batch.count; ++b) {
        const std::size_t at = batch.contact[b], c = order[at];
        copy_history(batch.history.data() + b * stride, stride, impl.next_wall_history.data() + c * stride);
        const WallContact& contact = detected[c].key;
        const GeometryBody& body = geometry_[contact.geometry];
        const std::size_t k = contact.slot;
        const Vec3 f = Batch::vector(batch.force, b);
        const Vec3 normal = Batch::vector(batch.normal, b);
        impl.wall_applied[at] = {static_cast<std::uint32_t>(k), f, Batch::vector(batch.torque_i, b) - batch.arm_i[b] * normal.cross(f)};
        const Vec3 point = p.position[k] - batch.arm_i[b] * normal;
        impl.body_applied[at] = {contact.geometry, f, (point - body.position).cross(-f) + Batch::vector(batch.torque_j, b)};
      }
      batch.count = 0;
    };
    for (std::size_t at = begin; at < end; ++at) {
      const std::size_t c = order[at];
      const WallContact& contact = detected[c].key;
      const GeometryBody& body = geometry_[contact.geometry];
      const Eigen::Matrix3d& rotation = impl.to_world[contact.geometry];
      const std::size_t k = contact.slot;
      const abi::SurfaceContact& s = detected[c].surface;
      const Vec3 point = rotation * Vec3(s.point[0], s.point[1], s.point[2]) + body.position;
      const Vec3 normal = rotation * Vec3(s.normal[0], s.normal[1], s.normal[2]);
      const double arm = p.radius[k] - s.overlap;
      const Vec3 relative = p.velocity[k] - arm * p.angular_velocity[k].cross(normal) - body.surface_velocity(point);
      const std::size_t type = wall_type(k, body);
      batches[type].add(static_cast<std::uint32_t>(at), s.overlap, normal, relative, p.angular_velocity[k], body.angular_velocity,
                        p.radius[k], 0.0, p.radius[k], p.mass[k], arm, 0.0, impl.next_wall_history.data() + c * stride, stride);
      if (batches[type].count == capacity) flush(type);
    }
    for (std::size_t type = 0; type < batches.size(); ++type)
      if (batches[type].count > 0) flush(type);
  };
  // The bodies' forces from this step's wall contacts, in the order above (the stepping thread,
  // after barrier C; only it reads them before the next force computation).
  auto wall_finish = [&] {
    for (auto& body : geometry_) body.force.setZero(), body.torque.setZero();
    for (const BodyApplied& applied : impl.body_applied) {
      GeometryBody& body = geometry_[applied.geometry];
      body.force -= applied.force;
      body.torque += applied.torque;
    }
    std::swap(impl.wall_contacts, impl.next_wall_contacts);
    std::swap(impl.wall_history, impl.next_wall_history);
  };

  // Half kicks of particle k: `twice` the second of the previous step and the first of this
  // one, with the same forces (each an addition of its own, as when they were separate loops).
  auto kick = [&](std::size_t k, auto twice) {
    const std::uint8_t flags = p.flags[k];
    if ((flags & particle_fixed_translation) == 0) {
      const double a = half_dt / p.mass[k];
      if constexpr (decltype(twice)::value) p.velocity[k] += a * p.force[k];
      p.velocity[k] += a * p.force[k];
    }
    if ((flags & particle_fixed_rotation) == 0) {
      const double b = half_dt / p.inertia[k];
      if constexpr (decltype(twice)::value) p.angular_velocity[k] += b * p.torque[k];
      p.angular_velocity[k] += b * p.torque[k];
    }
  };
  // The wall forces on the particles of [begin, end), each particle's in the order above, after
  // its pair forces: a pass over the step's few wall contacts.
  auto add_wall_forces = [&](std::size_t begin, std::size_t end) {
    for (const WallApplied& applied : impl.wall_applied)
      if (applied.slot >= begin && applied.slot < end) p.force[applied.slot] += applied.force, p.torque[applied.slot] += applied.torque;
  };
  // Phase 1 on particles [begin, end): the kicks, the drift, and (when `measure`) the largest
  // squared displacement since the list was built.
  auto kick_and_drift = [&](std::size_t begin, std::size_t end, auto twice, auto measure) {
    double worst = 0.0;
    for (std::size_t k = begin; k < end; ++k) {
      kick(k, twice);
      p.position[k] += dt * p.velocity[k];
      if constexpr (decltype(measure)::value) worst = larger_or_nan(worst, (p.position[k] - impl.position_at_build[k]).squaredNorm());
    }
    return worst;
  };

  const bool observe = !impl.observers.empty();
  std::exception_ptr error;  // the first exception of the stepping thread, rethrown after the region
  std::exception_ptr candidates_error;  // of the thread that finds the bodies' candidates
  // Set by the stepping thread and read by all after the next barrier; one flag per phase, so
  // that none is written while another thread may still be reading it.
  bool failed_start = false, failed_a = false, failed_s = false, failed_r = false, failed_w = false, failed_c = false, failed_o = false;
  bool rebuild_flagged = false, sources_active = false, moved = false;  // phase 1 -> after A
  bool rebuilding = false;                                              // phase S -> after S
  auto guarded = [&](bool& failed, auto&& work) {
    try {
      work();
    } catch (...) {
      error = std::current_exception();
      failed = true;
    }
  };
  StepBarrier barrier;

  const int summing_team = impl.summing_team;  // read once: every thread tests the same value
#pragma omp parallel num_threads(threads)
  {
    const int t = thread_index(), team = team_size();
    auto sync = [&](SpinPolicy& policy) { barrier.wait(team, policy); };
    if (summing_team != team) {  // a team of another size than the last: who sums what changes
      if (t == 0) assign_summing(team);
      sync(impl.serial_spin);
    }
    auto forces = [&] {
      if (t == 0) impl.gather_next.store(0, std::memory_order_relaxed);
      const auto pair_start = std::chrono::steady_clock::now();
      pair_forces_and_detection(t, team);
      impl.pair_shares.add_time(t, pair_start);
      sync(impl.phase_spin);  // B
      const std::size_t n = impl.gathered.size();
      constexpr std::size_t block = 512;
      auto gather_blocks = [&] {
        for (std::size_t begin = impl.gather_next.fetch_add(block, std::memory_order_relaxed); begin < n;
             begin = impl.gather_next.fetch_add(block, std::memory_order_relaxed))
          gather(begin, std::min(n, begin + block));
      };
      // The others gather while the stepping thread merges the wall contacts, then it helps.
      if (t == 0) guarded(failed_c, [&] { wall_merge(team); });
      gather_blocks();
      sync(impl.phase_spin);  // W
      if (failed_c) return;
      const auto wall_start = std::chrono::steady_clock::now();
      wall_compute(t, team);
      impl.wall_shares.add_time(t, wall_start);
      gather_blocks();
      sync(impl.phase_spin);  // C
      if (t == 0) wall_finish();
    };
    // The wall forces of the last force computation and the second half kick, for this
    // thread's particles (and the bodies, on the stepping thread).
    auto finish_step = [&](bool walls_pending) {
      const auto [begin, end] = particle_range(team, t);
      if (walls_pending) add_wall_forces(begin, end);
      for (std::size_t k = begin; k < end; ++k) kick(k, std::false_type{});
      if (t == 0)
        for (auto& body : geometry_) body.kick(half_dt, gravity);
    };

    bool failed = false, walls_pending = false, kick_pending = false;
    for (std::uint64_t step = 0; step < steps; ++step) {
      if (!impl.forces_valid) {
        // The first step (or the first after particles were added): forces at the start.
        if (t == 0) guarded(failed_start, [&] { maybe_rebuild(team); });
        sync(impl.serial_spin);
        if ((failed = failed_start)) break;
        forces();
        if ((failed = failed_c)) break;
        walls_pending = true;
      }
      // Phase 1: wall forces and the second half kick of the previous step, this step's first
      // half kick and drift, and how far the particles are from where the list was built.
      {
        const std::size_t n = p.size();
        const auto range = particle_range(team, t);
        const std::size_t begin = range.first, end = range.second;  // captured below: not a structured binding
        const bool measure = !impl.rebuild_needed && impl.position_at_build.size() == n;
        if (walls_pending) add_wall_forces(begin, end);
        auto with = [&](auto twice) {
          return measure ? kick_and_drift(begin, end, twice, std::true_type{}) : kick_and_drift(begin, end, twice, std::false_type{});
        };
        impl.worst_by_thread[static_cast<std::size_t>(t)] = kick_pending ? with(std::true_type{}) : with(std::false_type{});
        walls_pending = false;
      }
      if (t == 0) guarded(failed_a, [&] {
          for (auto& body : geometry_) {
            if (kick_pending) body.kick(half_dt, gravity);
            body.kick(half_dt, gravity);
            body.advance(dt);
          }
          time_ += dt;
          ++steps_;
          rebuild_flagged = impl.rebuild_needed || impl.position_at_build.size() != p.size();
          sources_active = std::any_of(impl.sources.begin(), impl.sources.end(), [](const Source& s) { return !s.source->finished(); });
          moved = !rebuild_flagged && bodies_moved();
        });
      sync(impl.phase_spin);  // A
      if ((failed = failed_a)) break;
      double worst = 0.0;
      for (std::size_t u = 0; u < static_cast<std::size_t>(team); ++u) worst = larger_or_nan(worst, impl.worst_by_thread[u]);
      // Not (worst <= limit): a NaN displacement (a blown-up particle) rebuilds, which stops it.
      if (rebuild_flagged || sources_active || moved || !(worst <= limit_sq)) {
        // Phase S: new particles from the sources, and the neighbour list when it is due.
        if (t == 0) guarded(failed_s, [&] {
            if (impl.position_at_build.size() != p.size()) impl.rebuild_needed = true;
            for (auto& s : impl.sources) {
              if (s.source->finished()) continue;
              auto& fresh = impl.fresh;
              const abi::ParticleView view{p.size(), p.position.empty() ? nullptr : p.position[0].data(), p.radius.data()};
              const std::size_t made = s.source->emit(time_, view, fresh.data(), fresh.size());
              check_emitted(static_cast<std::size_t>(&s - impl.sources.data()), made);
              for (std::size_t k = 0; k < made; ++k) {
                const auto& f = fresh[k];
                const std::size_t slot = p.add(Vec3(f.position[0], f.position[1], f.position[2]), f.radius,
                                               materials_[s.material].density, s.material, Vec3(f.velocity[0], f.velocity[1], f.velocity[2]));
                count_insertion_overlap(slot);
              }
              if (made > 0) impl.rebuild_needed = true;
            }
            // Nothing was added unless a rebuild is due, so the drift's displacement holds.
            if (!impl.rebuild_needed) impl.rebuild_needed = !(worst <= limit_sq) || moved;
            rebuilding = impl.rebuild_needed;
            if (rebuilding) begin_rebuild();
          });
        sync(impl.serial_spin);  // S
        if ((failed = failed_s)) break;
        if (rebuilding) {
          // Phase R: the team builds the new list's rows, the stepping thread joins them.
          try {
            build_row_blocks(t);
          } catch (...) {
            impl.row_errors[static_cast<std::size_t>(t)] = std::current_exception();
          }
          sync(impl.phase_spin);  // R
          if (t == 0) guarded(failed_r, [&] {
              std::exception_ptr first;
              for (auto& e : impl.row_errors) {
                if (!first) first = e;
                e = nullptr;
              }
              if (first) std::rethrow_exception(first);
              join_rebuild();
            });
          sync(impl.serial_spin);  // R2
          if ((failed = failed_r)) break;
          carry_contacts(t, team);
          sync(impl.phase_spin);  // R3
          if (t == 0) guarded(failed_r, [&] { end_rebuild(team); });
          if (t == team - 1) {  // perhaps not the stepping thread: an exception slot of its own
            try {
              find_wall_candidates();
            } catch (...) {
              candidates_error = std::current_exception();
              failed_w = true;
            }
          }
          sync(impl.serial_spin);  // R4
          if ((failed = failed_r || failed_w)) break;
        }
      }
      if (t == 0 && particle_steps != nullptr) *particle_steps += static_cast<double>(p.size());
      forces();
      if ((failed = failed_c)) break;
      walls_pending = kick_pending = true;
      if (observe && step + 1 < steps) {
        // Observers see every step: finish it, let them look, and go on.
        finish_step(walls_pending);
        walls_pending = kick_pending = false;
        sync(impl.phase_spin);  // K
        if (t == 0) guarded(failed_o, [&] {
            for (auto& observer : impl.observers) observer->on_step(*this);
            require_set_up_for_bodies();  // an observer driving a tool may have changed a body
            gravity = settings_.gravity;
          });
        sync(impl.observer_spin);  // O
        if ((failed = failed_o)) break;
      }
    }
    if (!failed && kick_pending) finish_step(walls_pending);
  }
  if (error) std::rethrow_exception(error);
  if (candidates_error) std::rethrow_exception(candidates_error);
  if (observe)
    for (auto& observer : impl.observers) observer->on_step(*this);
}

RunResult Simulation::run(const StopConditions& stop) {
  initialise();
  if (!stop.end_time && !stop.max_steps && !stop.kinetic_energy_per_particle && !stop.max_speed)
    throw Error("a run needs at least one stop condition");
  // A condition that can never be met would leave the run to the others, or run it forever.
  if (stop.end_time && !std::isfinite(*stop.end_time))
    throw Error(fmt::format("stop end_time must be finite, got {} s (leave it unset for no end time)", *stop.end_time));
  if (stop.kinetic_energy_per_particle && !(*stop.kinetic_energy_per_particle > 0.0 && std::isfinite(*stop.kinetic_energy_per_particle)))
    throw Error(fmt::format("stop kinetic_energy_per_particle must be positive and finite, got {} J: a mean energy never falls below it",
                            *stop.kinetic_energy_per_particle));
  if (stop.max_speed && !(*stop.max_speed > 0.0 && std::isfinite(*stop.max_speed)))
    throw Error(fmt::format("stop max_speed must be positive and finite, got {} m/s: no sphere is ever slower", *stop.max_speed));
  if (!(stop.settle_after >= 0.0 && std::isfinite(stop.settle_after)))
    throw Error(fmt::format("stop settle_after must be >= 0 and finite, got {} s", stop.settle_after));
  const auto started = std::chrono::steady_clock::now();
  const double start_time = time_;
  const std::uint64_t start_steps = steps_;
  double particle_steps = 0.0;
  RunResult result;
  const std::uint64_t interval = std::max<std::uint64_t>(1, stop.check_interval);
  const bool checks_state = stop.kinetic_energy_per_particle || stop.max_speed;
  while (result.stop_reason.empty()) {
    if (stop.end_time && time_ + 0.5 * time_step_ > *stop.end_time) {
      result.stop_reason = "end_time";
      break;
    }
    if (stop.max_steps && steps_ - start_steps >= *stop.max_steps) {
      result.stop_reason = "max_steps";
      break;
    }
    {
      // The steps up to the next state check, the step limit or the end time run in one
      // parallel region: the stop tests between them depend only on the clock.
      const std::uint64_t done = steps_ - start_steps;
      std::uint64_t count = checks_state ? interval - done % interval : std::uint64_t{1} << 16U;
      if (stop.max_steps) count = std::min(count, *stop.max_steps - done);
      if (stop.end_time) {
        double time = time_;
        std::uint64_t k = 0;
        while (k < count && !(time + 0.5 * time_step_ > *stop.end_time)) time += time_step_, ++k;
        count = k;
      }
      advance(count, &particle_steps);
    }
    if ((steps_ - start_steps) % interval != 0 || time_ < stop.settle_after || !sources_finished() || particles_.empty()) continue;
    // A NaN speed or energy compares false with any limit: the run would go on at rest.
    if (checks_state) require_finite_state(particles_, steps_, time_, time_step_);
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
