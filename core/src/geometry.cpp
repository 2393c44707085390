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

}  // namespace tilth
