#pragma once
// Finds plugin libraries on a search path and loads them with dlopen.
//
// A plugin named `foo` is the file libpushflow_foo.so. The search path is, in order: the graph file's plugin_path
// entries, the folders in $PUSHFLOW_PLUGIN_PATH (colon separated), then the build tree's plugin folder.
// Libraries stay loaded for the loader's lifetime, so nodes created from them stay valid.

#include <pushflow/node.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pushflow::runtime {

using NodePtr = std::unique_ptr<Node, void (*)(Node*)>;

class LoadedPlugin {
 public:
  LoadedPlugin(std::string name, std::string path, void* handle, const PluginEntry* entry)
      : name_(std::move(name)), path_(std::move(path)), handle_(handle), entry_(entry) {}
  ~LoadedPlugin();
  LoadedPlugin(const LoadedPlugin&) = delete;
  LoadedPlugin& operator=(const LoadedPlugin&) = delete;

  const std::string& name() const { return name_; }
  const std::string& path() const { return path_; }
  const char* summary() const { return entry_->summary; }
  NodePtr create() const { return NodePtr(entry_->create(), entry_->destroy); }

 private:
  std::string name_;
  std::string path_;
  void* handle_;
  const PluginEntry* entry_;
};

class PluginLoader {
 public:
  explicit PluginLoader(std::vector<std::string> search_path) : search_path_(std::move(search_path)) {}

  // graph_paths first, then $PUSHFLOW_PLUGIN_PATH, then the build default.
  static std::vector<std::string> default_search_path(const std::vector<std::string>& graph_paths = {});

  // Loads plugin `name`. Errors name the file tried and, for an ABI mismatch, both versions.
  Status load(const std::string& name, const LoadedPlugin** out);

  // Names of every plugin library found on the search path (not loaded), sorted, first occurrence wins.
  std::vector<std::string> available() const;

  const std::vector<std::string>& search_path() const { return search_path_; }

 private:
  std::string find_file(const std::string& name) const;

  std::vector<std::string> search_path_;
  std::map<std::string, std::unique_ptr<LoadedPlugin>> loaded_;
};

}  // namespace pushflow::runtime
