// SPDX-License-Identifier: MIT
#pragma once
// A geometry body: a shape (built-in or from a plugin) placed in the world with a pose, a
// material, and a prescribed motion. Forces and torques on it are summed every step.
#include <array>
#include <memory>
#include <optional>
#include <string>

#include "tilth/plugin/geometry_shape.hpp"
#include "tilth/types.hpp"

namespace tilth {

// A body that moves under gravity and the contact forces (the falling rod), instead of by a
// prescribed motion. Its degrees of freedom can be restricted: by default it only translates
// along world z.
struct RigidBodyDynamics {
  double mass = 0.0;                               // kg
  Vec3 principal_inertia = Vec3::Zero();           // kg m^2, about `position`, in the local frame
  std::array<bool, 3> free_translation{false, false, true};  // world x, y, z
  bool free_rotation = false;
  bool gravity = true;
};

struct GeometryBody {
  std::string name;
  std::shared_ptr<abi::GeometryShape> shape;
  MaterialId material = 0;
  // Pose: world = orientation * local + position.
  Vec3 position = Vec3::Zero();                      // m
  Quaternion orientation = Quaternion::Identity();
  // Prescribed motion, about `position`.
  Vec3 velocity = Vec3::Zero();          // m/s
  Vec3 angular_velocity = Vec3::Zero();  // rad/s, world frame
  // When set, the body moves under forces; `velocity` and `angular_velocity` are its state.
  std::optional<RigidBodyDynamics> dynamics;
  // Contact loads of the last step: force on the body (N) and torque about `position` (N m).
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();

  [[nodiscard]] Vec3 to_local(const Vec3& world) const { return orientation.conjugate() * (world - position); }
  [[nodiscard]] Vec3 to_world(const Vec3& local) const { return orientation * local + position; }
  [[nodiscard]] Vec3 direction_to_world(const Vec3& local) const { return orientation * local; }
  [[nodiscard]] Vec3 surface_velocity(const Vec3& world_point) const {
    return velocity + angular_velocity.cross(world_point - position);
  }
  // Advances the pose by its velocity and angular velocity over dt (s).
  void advance(double dt);
  // Half a velocity-Verlet kick over dt (s) of a body with dynamics; nothing for a prescribed one.
  void kick(double half_dt, const Vec3& gravity);
};

}  // namespace tilth
