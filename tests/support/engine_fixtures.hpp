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

}  // namespace tilth::testing
