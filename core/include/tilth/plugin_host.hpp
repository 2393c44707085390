// SPDX-License-Identifier: MIT
#pragma once
// Loads plugins and creates the objects their factories make. Every object a plugin creates
// is handed out as a shared_ptr whose deleter returns it to its factory and keeps the shared
// object loaded until then, so a plugin is never unloaded while something it made lives.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tilth/plugin/descriptor.hpp"

namespace tilth {

struct LoadedPlugin;  // one shared object (or the core's built-ins)

// Parameters in the form the ABI passes them, owning their strings.
class Parameters {
 public:
  // Sets `name`, replacing an earlier value of it (number or text).
  Parameters& set(std::string name, double value);
  Parameters& set(std::string name, std::string value);
  [[nodiscard]] bool empty() const { return numbers_.empty() && texts_.empty(); }
  // A view valid while this object lives and is not modified. It rebuilds the view's arrays,
  // so one Parameters is not to be viewed from two threads at once.
  [[nodiscard]] abi::ParameterList view() const;

 private:
  void forget(const std::string& name);
  std::vector<std::pair<std::string, double>> numbers_;
  std::vector<std::pair<std::string, std::string>> texts_;
  mutable std::vector<abi::NumberParameter> number_view_;
  mutable std::vector<abi::TextParameter> text_view_;
};

class PluginHost {
 public:
  // Registers the core's built-in geometry kinds.
  PluginHost();
  ~PluginHost();
  PluginHost(const PluginHost&) = delete;
  PluginHost& operator=(const PluginHost&) = delete;

  // Loads one plugin file now. Throws PluginError naming the file when it is missing, not a
  // shared object, has no descriptor, was built for another ABI or toolchain, or registers a
  // name another plugin already has. Loading the same file twice is a no-op.
  void load(const std::filesystem::path& file);

  // Directories searched, in order, for a name not yet registered: those added here, then
  // TILTH_PLUGIN_PATH (':'-separated), then the installed plugin folder next to the core library.
  void add_search_directory(const std::filesystem::path& directory);
  [[nodiscard]] std::vector<std::filesystem::path> search_directories() const;

  [[nodiscard]] std::shared_ptr<abi::ContactModel> create_contact_model(const std::string& name,
                                                                        const abi::PairSetup& setup);
  [[nodiscard]] std::shared_ptr<abi::GeometryShape> create_geometry(const std::string& kind, const Parameters& parameters);
  [[nodiscard]] std::shared_ptr<abi::ParticleSource> create_particle_source(const std::string& kind,
                                                                            const Parameters& parameters,
                                                                            std::uint64_t seed);

  [[nodiscard]] std::vector<std::string> contact_model_names() const;
  [[nodiscard]] std::vector<std::string> geometry_kind_names() const;
  [[nodiscard]] std::vector<std::string> particle_source_names() const;
  // Plugin file names (or "built-in") that registered each name.
  [[nodiscard]] std::string origin_of_contact_model(const std::string& name) const;
  // Why each .so file the search found could not be loaded (not a plugin, another ABI, ...), in
  // the order met; a search skips such files and goes on.
  [[nodiscard]] const std::vector<std::string>& search_failures() const { return search_failures_; }

  // The installed plugin folder (relative to the core library's own location).
  [[nodiscard]] static std::filesystem::path installed_plugin_directory();

 private:
  template <class Factory>
  struct Entry {
    const Factory* factory;
    std::shared_ptr<LoadedPlugin> plugin;
  };
  class Staging;
  enum class Kind { contact_model, geometry_kind, particle_source };

  // Makes sure `name` of `kind` is registered, searching the directories; throws listing
  // what is available otherwise.
  void require(Kind kind, const std::string& name);
  [[nodiscard]] bool registered(Kind kind, const std::string& name) const;
  // Loads `file`; returns false (with `why`) instead of throwing when `tolerant`.
  bool load_file(const std::filesystem::path& file, bool from_search, std::string* why);

  std::map<std::string, Entry<abi::ContactModelFactory>> contact_models_;
  std::map<std::string, Entry<abi::GeometryFactory>> geometry_kinds_;
  std::map<std::string, Entry<abi::ParticleSourceFactory>> particle_sources_;
  std::vector<std::shared_ptr<LoadedPlugin>> plugins_;
  std::vector<std::filesystem::path> extra_directories_;
  std::vector<std::filesystem::path> scanned_files_;
  std::vector<std::string> search_failures_;
};

}  // namespace tilth
