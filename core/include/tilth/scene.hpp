// SPDX-License-Identifier: MIT
#pragma once
// Scene files: YAML that describes a whole simulation. Every error names the file, line,
// column and key and says what was expected; unknown keys are errors.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tilth/simulation.hpp"

namespace tilth {

struct SceneOutput {
  std::optional<double> frame_interval;           // s between VTK frames
  std::optional<double> geometry_force_interval;  // s between geometry force samples
  bool progress = true;
};

struct Scene {
  std::filesystem::path file;
  std::unique_ptr<Simulation> simulation;
  StopConditions stop;
  // Where stop.end_time was given (`file:line:column`, or its `--set`), for checks made once the
  // time step is known; empty without one.
  std::string end_time_position;
  SceneOutput output;
  std::uint64_t seed = 1;
};

struct SceneOptions {
  // `key.path=value` overrides applied before reading (sequence items by index:
  // `interactions.0.parameters.friction=0.5`); the value is parsed as YAML.
  std::vector<std::string> set;
  std::optional<std::uint64_t> seed;
  std::optional<int> threads;
  std::shared_ptr<PluginHost> plugins;  // a fresh host when null
};

Scene load_scene(const std::filesystem::path& file, const SceneOptions& options = {});
// The same from text; `name` stands for the file in messages, relative paths resolve from `base`.
Scene load_scene_text(const std::string& yaml, const std::string& name, const std::filesystem::path& base,
                      const SceneOptions& options = {});

// Adds the observers the scene's `output:` asks for, writing under `directory`.
void attach_outputs(Scene& scene, const std::filesystem::path& directory);

}  // namespace tilth
