// SPDX-License-Identifier: MIT
// The reference models compute four contacts at a time (tilth/plugin/lanes.hpp) where their
// options allow: the results must be those of one contact at a time, bit for bit, on contacts
// that touch or not, stick or slide, turn or not, against spheres and walls, over several steps
// of history; and the SSE2 and AVX2 forms of the loop must agree.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "../../plugins/hertz_mindlin/hertz_mindlin.hpp"
#include "support/contact_probe.hpp"

namespace {

// A batch's arrays, filled with contacts of every kind the loops must select between.
struct Contacts {
  std::size_t count = 0, stride = 0;
  std::vector<double> overlap, normal, relative_velocity, omega_i, omega_j, radius_i, radius_j, effective_radius, effective_mass,
      history, force, torque_i, torque_j;

  Contacts(std::size_t n, std::size_t history_stride, std::uint64_t seed)
      : count(n),
        stride(history_stride),
        overlap(n),
        normal(3 * n),
        relative_velocity(3 * n),
        omega_i(3 * n),
        omega_j(3 * n),
        radius_i(n),
        radius_j(n),
        effective_radius(n),
        effective_mass(n),
        history(n * history_stride, 0.0),
        force(3 * n),
        torque_i(3 * n),
        torque_j(3 * n) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), fraction(0.0, 1.0);
    for (std::size_t c = 0; c < n; ++c) {
      radius_i[c] = 1e-3 + 1e-3 * fraction(random);
      radius_j[c] = c % 7 == 0 ? 0.0 : 1e-3 + 1e-3 * fraction(random);  // every seventh a wall
      effective_radius[c] = radius_j[c] > 0.0 ? radius_i[c] * radius_j[c] / (radius_i[c] + radius_j[c]) : radius_i[c];
      effective_mass[c] = 2610.0 * 4.0 / 3.0 * 3.14159 * effective_radius[c] * effective_radius[c] * effective_radius[c];
      // Mostly touching; some across a small gap (inside JKR's range), some exactly at zero, some
      // beyond any model's reach.
      overlap[c] = c % 11 == 0 ? 0.0 : (c % 5 == 0 ? -2e-7 * fraction(random) : 2e-5 * fraction(random));
      if (c % 13 == 0) overlap[c] = -1e-4;
      double n_sq = 0.0;
      for (int k = 0; k < 3; ++k) {
        normal[3 * c + k] = unit(random);
        n_sq += normal[3 * c + k] * normal[3 * c + k];
      }
      for (int k = 0; k < 3; ++k) normal[3 * c + k] /= std::sqrt(n_sq);
      // Slow (sticking) and fast (sliding) tangential motion; some bodies not turning at all.
      const double speed = c % 3 == 0 ? 1.0 : 1e-4;
      for (int k = 0; k < 3; ++k) {
        relative_velocity[3 * c + k] = speed * unit(random);
        omega_i[3 * c + k] = c % 4 == 0 ? 0.0 : 50.0 * unit(random);
        omega_j[3 * c + k] = c % 4 == 0 ? 0.0 : (c % 8 == 1 ? omega_i[3 * c + k] : 50.0 * unit(random));
      }
    }
  }
  [[nodiscard]] tilth::abi::ContactBatch batch(std::size_t first, std::size_t size) {
    return {size,
            1e-5,
            overlap.data() + first,
            normal.data() + 3 * first,
            relative_velocity.data() + 3 * first,
            omega_i.data() + 3 * first,
            omega_j.data() + 3 * first,
            radius_i.data() + first,
            radius_j.data() + first,
            effective_radius.data() + first,
            effective_mass.data() + first,
            history.data() + stride * first,
            stride,
            force.data() + 3 * first,
            torque_i.data() + 3 * first,
            torque_j.data() + 3 * first};
  }
  // The contacts move on a little, so the next step's history starts from this one's.
  void advance(std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (std::size_t c = 0; c < count; ++c) {
      overlap[c] += 2e-6 * unit(random);
      for (int k = 0; k < 3; ++k) relative_velocity[3 * c + k] *= 1.0 + 0.3 * unit(random);
    }
  }
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k], &b[k], sizeof(double)) != 0) {
      MESSAGE(fmt::format("first difference at {}: {:.17g} against {:.17g}", k, a[k], b[k]));
      return false;
    }
  return true;
}

// Runs `steps` steps of the same contacts through `whole` (the batch at once) and `one_by_one`
// (a batch of one per contact) and checks that forces, torques and history agree bit for bit.
template <class Whole, class OneByOne>
void check_lanes_match(std::size_t stride, Whole&& whole, OneByOne&& one_by_one) {
  constexpr std::size_t count = 203;  // 50 groups of four and three left over
  Contacts lanes(count, stride, 91), single(count, stride, 91);
  for (std::uint64_t step = 0; step < 6; ++step) {
    whole(lanes.batch(0, count));
    for (std::size_t c = 0; c < count; ++c) one_by_one(single.batch(c, 1));
    CHECK(same_bits(lanes.force, single.force));
    CHECK(same_bits(lanes.torque_i, single.torque_i));
    CHECK(same_bits(lanes.torque_j, single.torque_j));
    CHECK(same_bits(lanes.history, single.history));
    lanes.advance(500 + step);
    single.advance(500 + step);
  }
  // The check covers what it should: some contacts slide, some stick, some do not touch.
  std::size_t moving = 0;
  for (std::size_t c = 0; c < count; ++c) moving += lanes.force[3 * c] != 0.0 ? 1U : 0U;
  CHECK(moving > count / 2);
  CHECK(moving < count);
}

}  // namespace

TEST_SUITE("contact_lanes") {
  TEST_CASE("Hertz-Mindlin and JKR: four contacts at a time give the results of one at a time, bit for bit") {
    auto host = tilth::testing::build_tree_plugins();
    const tilth::abi::MaterialProperties soil{2610.0, 1.15e7, 0.41};
    struct Case {
      std::string model, rolling_model;
      double rolling_friction, surface_energy;
    };
    for (const Case& pair : {Case{"hertz_mindlin", "constant", 0.0, 0.0}, Case{"hertz_mindlin", "constant", 0.04, 0.0},
                             Case{"hertz_mindlin", "cdt", 0.04, 0.0}, Case{"jkr", "cdt", 0.04, 0.4}, Case{"jkr", "constant", 0.04, 0.4},
                             Case{"jkr", "constant", 0.0, 0.4}, Case{"jkr", "cdt", 0.04, 0.0}}) {
      CAPTURE(pair.model);
      CAPTURE(pair.rolling_model);
      CAPTURE(pair.rolling_friction);
      CAPTURE(pair.surface_energy);
      tilth::Parameters parameters;
      parameters.set("restitution", 0.522).set("friction", 0.6).set("rolling_friction", pair.rolling_friction);
      parameters.set("rolling_model", pair.rolling_model);
      if (pair.model == "jkr") parameters.set("surface_energy", pair.surface_energy);
      const auto model = host->create_contact_model(pair.model, tilth::abi::PairSetup{soil, soil, parameters.view()});
      const auto compute = [&](const tilth::abi::ContactBatch& batch) { model->compute(batch); };
      check_lanes_match(model->history_slots() + 1, compute, compute);  // a stride above the slots, as the core may give
    }
  }

  TEST_CASE("the SSE2 and AVX2 forms of the four-contact loop agree bit for bit") {
#if defined(__x86_64__) && defined(__GNUC__)
    if (!tilth::plugin::detail::processor_runs_avx2()) {
      MESSAGE("this processor has no AVX2: only the SSE2 form runs here");
      return;
    }
    const tilth::abi::MaterialProperties soil{2610.0, 1.15e7, 0.41};
    tilth::Parameters parameters;
    parameters.set("restitution", 0.522).set("friction", 0.6);
    const tilth::plugins::HertzMindlin model(tilth::abi::PairSetup{soil, soil, parameters.view()});
    auto contact = [&model](const auto& c, auto out, auto* history) { model.contact<0U>(c, out, history); };
    check_lanes_match(
        3, [&](const tilth::abi::ContactBatch& batch) { tilth::plugin::detail::contacts_in_lanes_avx2<3>(batch, contact); },
        [&](const tilth::abi::ContactBatch& batch) { tilth::plugin::detail::contacts_in_lanes<3>(batch, contact); });
    // The one-by-one side above ran batches of one, which are all left over; compare the SSE2
    // lanes themselves with the AVX2 lanes on whole batches.
    Contacts sse2(203, 3, 17), avx2(203, 3, 17);
    for (int step = 0; step < 4; ++step) {
      tilth::plugin::detail::contacts_in_lanes<3>(sse2.batch(0, 203), contact);
      tilth::plugin::detail::contacts_in_lanes_avx2<3>(avx2.batch(0, 203), contact);
      CHECK(same_bits(sse2.force, avx2.force));
      CHECK(same_bits(sse2.history, avx2.history));
    }
#else
    MESSAGE("not an x86-64 build: one form only");
#endif
  }
}
