// SPDX-License-Identifier: MIT
#pragma once
// Evaluates single contacts through a contact model's batch interface, as the core would,
// so that force laws can be checked against closed forms without running an engine.
#include <memory>
#include <vector>

#include "tilth/plugin_host.hpp"
#include "tilth/types.hpp"

namespace tilth::testing {

// A plugin host that finds the plugins of this build tree.
inline std::shared_ptr<PluginHost> build_tree_plugins() {
  auto host = std::make_shared<PluginHost>();
  host->add_search_directory(TILTH_TEST_PLUGIN_DIR);
  return host;
}

struct ContactForces {
  Vec3 force;     // on body i
  Vec3 torque_i;  // besides the moment of `force`
  Vec3 torque_j;
};

// One contact with its own history, evaluated step by step.
class ContactProbe {
 public:
  ContactProbe(PluginHost& host, const std::string& model, const abi::MaterialProperties& material_i,
               const abi::MaterialProperties& material_j, const Parameters& parameters)
      : model_(host.create_contact_model(model, abi::PairSetup{material_i, material_j, parameters.view()})),
        history_(std::max<std::size_t>(1, model_->history_slots()), 0.0) {}

  [[nodiscard]] const abi::ContactModel& model() const { return *model_; }
  std::vector<double>& history() { return history_; }

  // radius_j = 0 means a wall; effective radius and mass follow physics.md.
  ContactForces evaluate(double overlap, const Vec3& normal, const Vec3& relative_velocity, const Vec3& omega_i,
                         const Vec3& omega_j, double radius_i, double radius_j, double mass_i, double mass_j, double time_step) {
    const double r_eff = radius_j > 0.0 ? radius_i * radius_j / (radius_i + radius_j) : radius_i;
    const double m_eff = mass_j > 0.0 ? mass_i * mass_j / (mass_i + mass_j) : mass_i;
    ContactForces out{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    const abi::ContactBatch batch{1,
                                  time_step,
                                  &overlap,
                                  normal.data(),
                                  relative_velocity.data(),
                                  omega_i.data(),
                                  omega_j.data(),
                                  &radius_i,
                                  &radius_j,
                                  &r_eff,
                                  &m_eff,
                                  history_.data(),
                                  history_.size(),
                                  out.force.data(),
                                  out.torque_i.data(),
                                  out.torque_j.data()};
    model_->compute(batch);
    return out;
  }

 private:
  std::shared_ptr<abi::ContactModel> model_;
  std::vector<double> history_;
};

}  // namespace tilth::testing
