// SPDX-License-Identifier: MIT
#pragma once
// The one entry point of a plugin: a plain descriptor behind a Boost.DLL alias.
#include "tilth/plugin/contact_model.hpp"
#include "tilth/plugin/geometry_shape.hpp"
#include "tilth/plugin/particle_source.hpp"

namespace tilth::abi {

// The core's registry as a plugin sees it during registration. Each call returns
// Status::invalid_argument when the name is already taken (the core reports both files).
// Called only from inside PluginDescriptor::register_plugin, on the loading thread.
class Registry {
 public:
  virtual Status add_contact_model(const ContactModelFactory& factory) noexcept = 0;
  virtual Status add_geometry_kind(const GeometryFactory& factory) noexcept = 0;
  virtual Status add_particle_source(const ParticleSourceFactory& factory) noexcept = 0;

 protected:
  ~Registry() = default;
};

struct PluginDescriptor {
  std::uint32_t abi_version;  // abi::abi_version when the plugin was built; checked first
  const char* toolchain;      // TILTH_TOOLCHAIN_TAG when the plugin was built
  const char* name;           // the plugin's name, e.g. "tilth-hertz-mindlin"
  const char* version;        // the plugin's own version, e.g. "0.1.0"
  // Adds the plugin's factories. Returns ok, or an error with a message in `message`.
  Status (*register_plugin)(Registry& registry, MessageBuffer message);
};

// Name of the exported alias the core looks up.
inline constexpr const char* descriptor_symbol = "tilth_plugin_descriptor";

}  // namespace tilth::abi
