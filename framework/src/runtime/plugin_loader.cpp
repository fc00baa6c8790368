#include <pushflow/runtime/plugin_loader.h>

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

namespace pushflow::runtime {
namespace fs = std::filesystem;

namespace {
constexpr const char* kPrefix = "libpushflow_";
constexpr const char* kSuffix = ".so";

std::string library_file_name(const std::string& plugin) { return kPrefix + plugin + kSuffix; }

// An installed runtime (<libdir>/libpushflow_runtime.so) finds the shipped plugins beside itself, wherever the
// prefix was moved; the runtime in the build tree has none there and uses the build tree's plugin folder.
std::string default_plugin_dir() {
  Dl_info info;
  if (dladdr(reinterpret_cast<const void*>(&default_plugin_dir), &info) != 0 && info.dli_fname != nullptr) {
    const fs::path installed =
        fs::path(info.dli_fname).parent_path() / PUSHFLOW_INSTALLED_PLUGIN_DIR_FROM_LIBDIR;
    std::error_code ec;
    if (fs::is_directory(installed, ec)) return installed.lexically_normal().string();
  }
  return PUSHFLOW_DEFAULT_PLUGIN_DIR;
}

std::vector<std::string> split_path_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ':'))
    if (!item.empty()) out.push_back(item);
  return out;
}
}  // namespace

LoadedPlugin::~LoadedPlugin() {
  // Plugins are deliberately not dlclose'd: code from them (e.g. destructors of shared payloads or spdlog sinks)
  // may still run during process exit.
  (void)handle_;
}

std::vector<std::string> PluginLoader::default_search_path(const std::vector<std::string>& graph_paths) {
  std::vector<std::string> path = graph_paths;
  if (const char* env = std::getenv("PUSHFLOW_PLUGIN_PATH")) {
    for (auto& p : split_path_list(env)) path.push_back(p);
  }
  path.push_back(default_plugin_dir());
  return path;
}

std::string PluginLoader::find_file(const std::string& name) const {
  for (const std::string& dir : search_path_) {
    const fs::path candidate = fs::path(dir) / library_file_name(name);
    std::error_code ec;
    if (fs::exists(candidate, ec)) return candidate.string();
  }
  return "";
}

Status PluginLoader::load(const std::string& name, const LoadedPlugin** out) {
  if (auto it = loaded_.find(name); it != loaded_.end()) {
    *out = it->second.get();
    return Status::Ok();
  }
  const std::string path = find_file(name);
  if (path.empty()) {
    std::ostringstream msg;
    msg << "plugin '" << name << "' not found: no " << library_file_name(name) << " in";
    for (const auto& dir : search_path_) msg << " " << dir;
    std::ostringstream names;
    for (const auto& n : available()) names << (names.tellp() > 0 ? ", " : "") << n;
    msg << " (available: " << (names.str().empty() ? "none" : names.str()) << ")";
    return Status::Error(msg.str());
  }
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) return StatusBuilder() << "cannot load plugin '" << name << "' from " << path << ": " << dlerror();
  using EntryFn = const PluginEntry* (*)();
  auto entry_fn = reinterpret_cast<EntryFn>(dlsym(handle, PUSHFLOW_PLUGIN_ENTRY_SYMBOL));
  if (!entry_fn) {
    return StatusBuilder() << path << " is not a pushflow plugin: it exports no " << PUSHFLOW_PLUGIN_ENTRY_SYMBOL
                           << "() (use PUSHFLOW_PLUGIN)";
  }
  const PluginEntry* entry = entry_fn();
  if (!entry || entry->abi_version != kAbiVersion) {
    return StatusBuilder() << "plugin '" << name << "' (" << path << ") was built for plugin ABI version "
                           << (entry ? std::to_string(entry->abi_version) : "?") << ", but this pushflow has ABI version "
                           << kAbiVersion << ": rebuild the plugin against this SDK";
  }
  auto plugin = std::make_unique<LoadedPlugin>(name, path, handle, entry);
  *out = plugin.get();
  loaded_[name] = std::move(plugin);
  return Status::Ok();
}

std::vector<std::string> PluginLoader::available() const {
  std::set<std::string> names;
  const std::string prefix = kPrefix, suffix = kSuffix;
  for (const std::string& dir : search_path_) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string file = entry.path().filename().string();
      if (file.size() > prefix.size() + suffix.size() && file.rfind(prefix, 0) == 0 &&
          file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0) {
        names.insert(file.substr(prefix.size(), file.size() - prefix.size() - suffix.size()));
      }
    }
  }
  return {names.begin(), names.end()};
}

}  // namespace pushflow::runtime
