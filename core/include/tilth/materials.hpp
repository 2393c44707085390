// SPDX-License-Identifier: MIT
#pragma once
#include <string>

#include "tilth/plugin/contact_model.hpp"

namespace tilth {

struct Material {
  std::string name;
  double density;        // kg/m^3
  double shear_modulus;  // Pa
  double poisson_ratio;  // -

  [[nodiscard]] abi::MaterialProperties properties() const { return {density, shear_modulus, poisson_ratio}; }
  // Throws tilth::Error naming the offending property unless all are physical.
  void validate() const;
};

// Rayleigh time step (s) of a sphere of radius `radius` (m): pi R sqrt(rho/G) / (0.1631 nu + 0.8766).
double rayleigh_time(const Material& material, double radius);

}  // namespace tilth
