#pragma once
// Helpers shared by the framework tests: run or validate graph text with the plugins of the build tree and the
// test doubles of tests/plugins.

#include <pushflow/runtime/executor.h>
#include <pushflow/runtime/graph_file.h>
#include <pushflow/runtime/plugin_loader.h>
#include <pushflow/runtime/validator.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace pushflow::testing {

inline std::vector<std::string> test_search_path() {
  return runtime::PluginLoader::default_search_path({PUSHFLOW_TEST_PLUGIN_DIR});
}

struct Loaded {
  std::unique_ptr<runtime::PluginLoader> loader;
  runtime::ResolvedGraph graph;
};

inline Status load_text(const std::string& text, Loaded* out, const std::vector<std::string>& sets = {}) {
  runtime::GraphFile file;
  PF_RETURN_IF_ERROR(runtime::parse_graph_text(text, "test.pbtxt", &file));
  for (const auto& s : sets) PF_RETURN_IF_ERROR(runtime::apply_override(s, &file));
  out->loader = std::make_unique<runtime::PluginLoader>(test_search_path());
  return runtime::validate_graph(file, *out->loader, &out->graph);
}

// Validates and runs graph text; fails the test on any error.
inline runtime::RunReport run_text(const std::string& text, Status* run_status = nullptr) {
  Loaded g;
  const Status s = load_text(text, &g);
  EXPECT_TRUE(s.ok()) << s.message();
  runtime::RunReport report;
  if (!s.ok()) return report;
  runtime::Executor executor(&g.graph);
  const Status r = executor.run({}, &report);
  if (run_status) *run_status = r;
  else EXPECT_TRUE(r.ok()) << r.message();
  return report;
}

inline std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "pushflow_tests";
  std::filesystem::create_directories(dir);
  return (dir / (name + "_" + std::to_string(::getpid()))).string();
}

inline std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

inline const runtime::EdgeReport& edge(const runtime::RunReport& r, const std::string& to) {
  for (const auto& e : r.edges)
    if (e.to == to) return e;
  ADD_FAILURE() << "no edge into " << to;
  static runtime::EdgeReport none;
  return none;
}

inline uint64_t drops(const runtime::EdgeReport& e, runtime::DropReason reason) {
  return e.stats.drops[static_cast<size_t>(reason)];
}

inline const runtime::NodeReport& node(const runtime::RunReport& r, const std::string& name) {
  for (const auto& n : r.nodes)
    if (n.name == name) return n;
  ADD_FAILURE() << "no node " << name;
  static runtime::NodeReport none;
  return none;
}

}  // namespace pushflow::testing
