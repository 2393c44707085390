// SPDX-License-Identifier: MIT
#include "tilth/plugin_host.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>

#include <dlfcn.h>

#include "builtins.hpp"
#include "tilth/error.hpp"

namespace tilth {

namespace fs = std::filesystem;

struct LoadedPlugin {
  std::string name;
  std::string version;
  fs::path file;                                       // empty for the built-ins
  std::optional<boost::dll::shared_library> library;  // unloaded when the last owner goes
  [[nodiscard]] std::string origin() const { return file.empty() ? std::string("built-in") : file.string(); }
};

// Setting a name again replaces its value (number or text): a list with a name twice is one a
// plugin refuses, in words ("unknown parameter") that would not say why.
void Parameters::forget(const std::string& name) {
  std::erase_if(numbers_, [&](const auto& entry) { return entry.first == name; });
  std::erase_if(texts_, [&](const auto& entry) { return entry.first == name; });
}
Parameters& Parameters::set(std::string name, double value) {
  forget(name);
  numbers_.emplace_back(std::move(name), value);
  return *this;
}
Parameters& Parameters::set(std::string name, std::string value) {
  forget(name);
  texts_.emplace_back(std::move(name), std::move(value));
  return *this;
}
abi::ParameterList Parameters::view() const {
  number_view_.clear();
  text_view_.clear();
  for (const auto& [name, value] : numbers_) number_view_.push_back({name.c_str(), value});
  for (const auto& [name, value] : texts_) text_view_.push_back({name.c_str(), value.c_str()});
  return {number_view_.data(), number_view_.size(), text_view_.data(), text_view_.size()};
}

// Collects one plugin's registrations, then commits them only if all succeed, so a plugin
// that fails half way registers nothing.
class PluginHost::Staging final : public abi::Registry {
 public:
  Staging(PluginHost& host, std::shared_ptr<LoadedPlugin> plugin) : host_(host), plugin_(std::move(plugin)) {}
  abi::Status add_contact_model(const abi::ContactModelFactory& factory) noexcept override {
    return stage(host_.contact_models_, contact_models_, factory, "contact model");
  }
  abi::Status add_geometry_kind(const abi::GeometryFactory& factory) noexcept override {
    return stage(host_.geometry_kinds_, geometry_kinds_, factory, "geometry kind");
  }
  abi::Status add_particle_source(const abi::ParticleSourceFactory& factory) noexcept override {
    return stage(host_.particle_sources_, particle_sources_, factory, "particle source");
  }
  void commit() {
    for (auto& [name, entry] : contact_models_) host_.contact_models_.emplace(name, entry);
    for (auto& [name, entry] : geometry_kinds_) host_.geometry_kinds_.emplace(name, entry);
    for (auto& [name, entry] : particle_sources_) host_.particle_sources_.emplace(name, entry);
  }
  [[nodiscard]] const std::string& conflict() const { return conflict_; }

 private:
  template <class Factory>
  abi::Status stage(const std::map<std::string, Entry<Factory>>& existing, std::map<std::string, Entry<Factory>>& staged,
                    const Factory& factory, const char* what) noexcept {
    try {
      const char* raw_name = factory.name();
      const std::string name = raw_name != nullptr ? raw_name : "";
      if (name.empty()) {
        conflict_ = fmt::format("registers a {} with an empty name", what);
        return abi::Status::invalid_argument;
      }
      if (auto found = existing.find(name); found != existing.end()) {
        conflict_ = fmt::format("registers {} '{}', which {} already registered", what, name, found->second.plugin->origin());
        return abi::Status::invalid_argument;
      }
      if (staged.contains(name)) {
        conflict_ = fmt::format("registers {} '{}' twice", what, name);
        return abi::Status::invalid_argument;
      }
      staged.emplace(name, Entry<Factory>{&factory, plugin_});
      return abi::Status::ok;
    } catch (...) {
      conflict_ = fmt::format("registering a {} failed (out of memory?)", what);
      return abi::Status::failed;
    }
  }
  PluginHost& host_;
  std::shared_ptr<LoadedPlugin> plugin_;
  std::map<std::string, Entry<abi::ContactModelFactory>> contact_models_;
  std::map<std::string, Entry<abi::GeometryFactory>> geometry_kinds_;
  std::map<std::string, Entry<abi::ParticleSourceFactory>> particle_sources_;
  std::string conflict_;
};

PluginHost::PluginHost() {
  auto builtin = std::make_shared<LoadedPlugin>();
  builtin->name = "tilth-core";
  Staging staging(*this, builtin);
  if (detail::register_builtin_shapes(staging) != abi::Status::ok)
    throw PluginError("the core's built-in registrations failed: " + staging.conflict());
  staging.commit();
  plugins_.push_back(std::move(builtin));
}

PluginHost::~PluginHost() = default;

void PluginHost::load(const fs::path& file) { load_file(file, false, nullptr); }

namespace {

// A plugin's message, cut at the buffer's end should the plugin not have ended it.
std::string message_text(std::array<char, 1024>& message) {
  message.back() = '\0';
  return {message.data()};
}

// The dynamic loader's reason for refusing `file` (Boost.DLL reports only "Bad file
// descriptor"): dlerror() of the failed load, or of a second try should Boost have read it.
std::string loader_reason(const fs::path& file) {
  if (const char* reason = ::dlerror(); reason != nullptr) return reason;
  if (void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL); handle != nullptr) {
    ::dlclose(handle);
    return "the loader refused it once, then loaded it";
  }
  const char* reason = ::dlerror();
  return reason != nullptr ? reason : "the loader gave no reason";
}

bool starts_with_elf_magic(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::array<char, 4> magic{};
  in.read(magic.data(), magic.size());
  return in && magic[0] == 0x7f && magic[1] == 'E' && magic[2] == 'L' && magic[3] == 'F';
}

}  // namespace

bool PluginHost::load_file(const fs::path& file, bool from_search, std::string* why) {
  auto fail = [&](const std::string& reason) {
    const std::string message = fmt::format("plugin '{}': {}", file.string(), reason);
    if (why != nullptr) {
      *why = message;
      return false;
    }
    throw PluginError(message);
  };
  std::error_code ec;
  if (!fs::exists(file, ec)) return fail("file not found");
  if (!fs::is_regular_file(file, ec)) return fail("not a regular file");
  const fs::path canonical = fs::canonical(file, ec);
  for (const auto& plugin : plugins_)
    if (!plugin->file.empty() && plugin->file == canonical) return true;
  // Refuse anything that is not ELF before handing it to the dynamic loader.
  if (!starts_with_elf_magic(canonical)) return fail("not a shared object (no ELF header)");

  auto plugin = std::make_shared<LoadedPlugin>();
  plugin->file = canonical;
  boost::dll::shared_library library;
  boost::dll::fs::error_code load_error;
  library.load(canonical, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local, load_error);
  if (load_error) return fail(fmt::format("cannot be loaded as a shared object: {}", loader_reason(canonical)));
  if (!library.has(abi::descriptor_symbol))
    return fail(fmt::format("not a tilth plugin: it exports no '{}' (declare one with TILTH_PLUGIN)", abi::descriptor_symbol));

  const abi::PluginDescriptor* descriptor = nullptr;
  try {
    descriptor = library.get_alias<const abi::PluginDescriptor*()>(abi::descriptor_symbol)();
  } catch (const std::exception& error) {
    return fail(fmt::format("reading its descriptor failed: {}", error.what()));
  }
  if (descriptor == nullptr) return fail("its descriptor is null");
  const std::uint32_t theirs = descriptor->abi_version;
  if (abi::version_major(theirs) != abi::version_major(abi::abi_version) ||
      abi::version_minor(theirs) > abi::version_minor(abi::abi_version))
    return fail(fmt::format("built for plugin ABI {}.{}.{}, but this tilth provides ABI {}.{}.{} (same major, minor not newer)",
                            abi::version_major(theirs), abi::version_minor(theirs), abi::version_patch(theirs),
                            abi::version_major(abi::abi_version), abi::version_minor(abi::abi_version),
                            abi::version_patch(abi::abi_version)));
  const std::string toolchain = descriptor->toolchain != nullptr ? descriptor->toolchain : "";
  if (toolchain != TILTH_TOOLCHAIN_TAG)
    return fail(fmt::format("built with toolchain '{}', but this tilth was built with '{}'", toolchain, TILTH_TOOLCHAIN_TAG));
  if (descriptor->name == nullptr || descriptor->register_plugin == nullptr)
    return fail("its descriptor has no name or no registration function");
  plugin->name = descriptor->name;
  plugin->version = descriptor->version != nullptr ? descriptor->version : "";
  for (const auto& loaded : plugins_) {
    if (loaded->name != plugin->name) continue;
    // A plugin of the same name found later in the search order is shadowed by the first: not
    // loaded, and said among the search's failures (`tilth plugins` lists them), not dropped
    // unseen (a copied example whose descriptor name was left unchanged).
    if (from_search) {
      search_failures_.push_back(fmt::format("plugin '{}': not loaded: its plugin name '{}' is that of {}, found first (give each "
                                             "plugin a name of its own in TILTH_PLUGIN)",
                                             file.string(), plugin->name, loaded->origin()));
      return true;
    }
    return fail(fmt::format("plugin '{}' is already loaded from {}", plugin->name, loaded->origin()));
  }

  plugin->library = std::move(library);
  Staging staging(*this, plugin);
  std::array<char, 1024> message{};
  abi::Status status = abi::Status::ok;
  // An exception out of the registration is a failed registration. Its text is copied here,
  // while the plugin that defines its type is still loaded (reading it after the unload crashed).
  std::string thrown;
  try {
    status = descriptor->register_plugin(staging, abi::MessageBuffer{message.data(), message.size()});
  } catch (const std::exception& error) {
    thrown = fmt::format("its registration threw: {}", error.what());
  } catch (...) {
    thrown = "its registration threw an exception that is no std::exception";
  }
  // A clash fails the whole load even when the plugin ignored the refusal and returned ok:
  // committing the rest would give a half-registered plugin.
  if (!thrown.empty() || status != abi::Status::ok || !staging.conflict().empty()) {
    const std::string text = message_text(message);
    const std::string reason = !thrown.empty()             ? thrown
                               : !staging.conflict().empty() ? staging.conflict()
                               : !text.empty()               ? text
                                                             : std::string("its registration failed");
    return fail(reason);
  }
  staging.commit();
  plugins_.push_back(std::move(plugin));
  return true;
}

void PluginHost::add_search_directory(const fs::path& directory) { extra_directories_.push_back(directory); }

fs::path PluginHost::installed_plugin_directory() {
  // The core library lives in <prefix>/<libdir>; plugins in <prefix>/<libdir>/tilth/plugins.
  // The build tree mirrors that layout.
  boost::dll::fs::error_code ec;
  const fs::path self = boost::dll::this_line_location(ec);
  if (ec) return {};
  return self.parent_path() / "tilth" / "plugins";
}

std::vector<fs::path> PluginHost::search_directories() const {
  std::vector<fs::path> directories = extra_directories_;
  if (const char* path = std::getenv("TILTH_PLUGIN_PATH"); path != nullptr) {
    std::string list = path;
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t end = std::min(list.find(':', start), list.size());
      if (end > start) directories.emplace_back(list.substr(start, end - start));
      start = end + 1;
    }
  }
  if (auto installed = installed_plugin_directory(); !installed.empty()) directories.push_back(installed);
  return directories;
}

bool PluginHost::registered(Kind kind, const std::string& name) const {
  switch (kind) {
    case Kind::contact_model: return contact_models_.contains(name);
    case Kind::geometry_kind: return geometry_kinds_.contains(name);
    case Kind::particle_source: return particle_sources_.contains(name);
  }
  return false;
}

void PluginHost::require(Kind kind, const std::string& name) {
  if (registered(kind, name)) return;
  std::vector<std::string> failures;
  for (const auto& directory : search_directories()) {
    std::error_code ec;
    if (!fs::is_directory(directory, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& item : fs::directory_iterator(directory, ec))
      if (item.path().extension() == ".so") files.push_back(item.path());
    std::sort(files.begin(), files.end());  // a fixed order, whatever the file system's
    for (const auto& file : files) {
      if (std::find(scanned_files_.begin(), scanned_files_.end(), file) != scanned_files_.end()) continue;
      scanned_files_.push_back(file);
      std::string why;
      if (!load_file(file, true, &why)) {
        failures.push_back(why);
        search_failures_.push_back(why);
      }
    }
    if (registered(kind, name)) {
      for (const auto& failure : failures) fmt::print(stderr, "tilth: warning: {}\n", failure);
      return;
    }
  }
  const char* what = kind == Kind::contact_model ? "contact model" : kind == Kind::geometry_kind ? "geometry kind" : "particle source";
  const auto names = kind == Kind::contact_model   ? contact_model_names()
                     : kind == Kind::geometry_kind ? geometry_kind_names()
                                                   : particle_source_names();
  std::string message = fmt::format("unknown {} '{}' (available: {})", what, name, names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", ")));
  std::vector<std::string> searched;
  for (const auto& directory : search_directories()) searched.push_back(directory.string());
  message += fmt::format("; searched: {}", searched.empty() ? "nothing" : fmt::format("{}", fmt::join(searched, ", ")));
  for (const auto& failure : failures) message += "; " + failure;
  throw PluginError(message);
}

namespace {

template <class Product, class Factory>
std::shared_ptr<Product> adopt(Product* product, const Factory* factory, std::shared_ptr<LoadedPlugin> plugin) {
  // The deleter holds the plugin, so its library stays loaded while the product lives.
  return std::shared_ptr<Product>(product, [factory, plugin = std::move(plugin)](Product* p) { factory->destroy(p); });
}

std::string message_or(std::array<char, 1024>& message, const char* fallback) {
  std::string text = message_text(message);
  return !text.empty() ? text : std::string(fallback);
}

}  // namespace

std::shared_ptr<abi::ContactModel> PluginHost::create_contact_model(const std::string& name, const abi::PairSetup& setup) {
  require(Kind::contact_model, name);
  const auto& entry = contact_models_.at(name);
  std::array<char, 1024> message{};
  abi::ContactModel* model = entry.factory->create(setup, abi::MessageBuffer{message.data(), message.size()});
  if (model == nullptr) throw Error(fmt::format("contact model '{}': {}", name, message_or(message, "creation failed")));
  return adopt(model, entry.factory, entry.plugin);
}

std::shared_ptr<abi::GeometryShape> PluginHost::create_geometry(const std::string& kind, const Parameters& parameters) {
  require(Kind::geometry_kind, kind);
  const auto& entry = geometry_kinds_.at(kind);
  std::array<char, 1024> message{};
  abi::GeometryShape* shape = entry.factory->create(parameters.view(), abi::MessageBuffer{message.data(), message.size()});
  if (shape == nullptr) throw Error(fmt::format("geometry '{}': {}", kind, message_or(message, "creation failed")));
  return adopt(shape, entry.factory, entry.plugin);
}

std::shared_ptr<abi::ParticleSource> PluginHost::create_particle_source(const std::string& kind, const Parameters& parameters,
                                                                        std::uint64_t seed) {
  require(Kind::particle_source, kind);
  const auto& entry = particle_sources_.at(kind);
  std::array<char, 1024> message{};
  abi::ParticleSource* source = entry.factory->create(parameters.view(), seed, abi::MessageBuffer{message.data(), message.size()});
  if (source == nullptr) throw Error(fmt::format("particle source '{}': {}", kind, message_or(message, "creation failed")));
  return adopt(source, entry.factory, entry.plugin);
}

namespace {
template <class Map>
std::vector<std::string> names_of(const Map& map) {
  std::vector<std::string> names;
  for (const auto& item : map) names.push_back(item.first);
  return names;
}
}  // namespace

std::vector<std::string> PluginHost::contact_model_names() const { return names_of(contact_models_); }
std::vector<std::string> PluginHost::geometry_kind_names() const { return names_of(geometry_kinds_); }
std::vector<std::string> PluginHost::particle_source_names() const { return names_of(particle_sources_); }
std::string PluginHost::origin_of_contact_model(const std::string& name) const {
  auto found = contact_models_.find(name);
  return found == contact_models_.end() ? std::string() : found->second.plugin->origin();
}

}  // namespace tilth
