// SPDX-License-Identifier: MIT
#pragma once
// Small worlds for physics checks through the whole engine.
#include <cmath>
#include <numbers>
#include <string>

#include "support/contact_probe.hpp"
#include "tilth/shapes.hpp"
#include "tilth/simulation.hpp"

namespace tilth::testing {

// The seed paper's soil (Table 3).
inline Material seed_soil() { return {"soil", 2610.0, 1.15e7, 0.41}; }

// A contact model and the parameters it needs besides restitution and friction, so the same
// checks run on every Hertzian model (JKR with surface_energy 0 must behave as Hertz-Mindlin).
struct ModelUnderTest {
  std::string name;
  Parameters extra;
};

inline Parameters with_extra(const ModelUnderTest& model, double restitution, double friction, double rolling_friction) {
  Parameters parameters = model.extra;
  parameters.set("restitution", restitution).set("friction", friction).set("rolling_friction", rolling_friction);
  return parameters;
}

// A world with one soil material and a soil "wall" material (same properties), gravity off.
struct SoilWorld {
  std::unique_ptr<Simulation> simulation;
  MaterialId soil = 0, wall = 0;

  SoilWorld(const ModelUnderTest& model, double restitution, double friction, double rolling_friction)
      : simulation(std::make_unique<Simulation>(build_tree_plugins())) {
    soil = simulation->add_material(seed_soil());
    Material wall_material = seed_soil();
    wall_material.name = "wall";
    wall = simulation->add_material(wall_material);
    const Parameters parameters = with_extra(model, restitution, friction, rolling_friction);
    simulation->set_interaction(soil, soil, model.name, parameters);
    simulation->set_interaction(soil, wall, model.name, parameters);
    simulation->set_interaction(wall, wall, model.name, parameters);
    simulation->settings().gravity = Vec3::Zero();
  }
  GeometryId add_plane(const Vec3& point, const Vec3& normal) {
    GeometryBody body;
    body.name = "plane" + std::to_string(simulation->geometry().size());
    body.shape = make_plane();
    body.material = wall;
    body.position = point;
    body.orientation = Quaternion::FromTwoVectors(Vec3::UnitZ(), normal.normalized());
    return simulation->add_geometry(std::move(body));
  }
};

inline double rayleigh_time_of_seed_soil(double radius) { return rayleigh_time(seed_soil(), radius); }

// Sets the sphere in slot 0, resting on a plane z = 0, rolling along +x at 0.3 m/s without
// slip, and returns its deceleration (m/s^2) between steps 500 and 2,500, or NaN when it has
// stopped by then (the closed form (5/7) mu_r g of a constant rolling torque needs it moving).
inline double rolling_deceleration(Simulation& sim) {
  auto& p = sim.particles();
  const double speed = 0.3, arm = p.position[0].z();  // the core's arm R - delta
  p.velocity[0] = Vec3(speed, 0, 0);
  p.angular_velocity[0] = Vec3(0, speed / arm, 0);
  for (int k = 0; k < 500; ++k) sim.step();
  const double v1 = p.velocity[0].x(), t1 = sim.time();
  for (int k = 0; k < 2000; ++k) sim.step();
  const double v2 = p.velocity[0].x(), t2 = sim.time();
  return v2 > 0.0 ? -(v2 - v1) / (t2 - t1) : std::nan("");
}

}  // namespace tilth::testing
