// SPDX-License-Identifier: MIT
#include "tilth/geometry.hpp"

namespace tilth {

void GeometryBody::advance(double dt) {
  position += velocity * dt;
  const double angle = angular_velocity.norm() * dt;
  if (angle > 0.0) {
    orientation = Quaternion(Eigen::AngleAxisd(angle, angular_velocity.normalized())) * orientation;
    orientation.normalize();
  }
}

void GeometryBody::kick(double half_dt, const Vec3& gravity) {
  if (!dynamics) return;
  const RigidBodyDynamics& d = *dynamics;
  const Vec3 acceleration = force / d.mass + (d.gravity ? gravity : Vec3::Zero());
  for (int axis = 0; axis < 3; ++axis)
    if (d.free_translation[axis]) velocity[axis] += half_dt * acceleration[axis];
  if (d.free_rotation) {
    // Euler's equations in the body frame, explicit in the gyroscopic term (small at DEM steps).
    const Vec3 omega_body = orientation.conjugate() * angular_velocity;
    const Vec3 torque_body = orientation.conjugate() * torque;
    const Vec3 momentum = d.principal_inertia.cwiseProduct(omega_body);
    const Vec3 change = (torque_body - omega_body.cross(momentum)).cwiseQuotient(d.principal_inertia);
    angular_velocity = orientation * (omega_body + half_dt * change);
  }
}

}  // namespace tilth
