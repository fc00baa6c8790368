#pragma once
// The `pushflow` command line: shared argument handling and one function per verb.

#include <pushflow/runtime/plugin_loader.h>
#include <pushflow/runtime/validator.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pushflow::cli {

// Exit codes.
enum Exit : int {
  kOk = 0,
  kUsage = 1,        // bad command line
  kInvalid = 2,      // the graph or a plugin is invalid
  kRunFailed = 3,    // a node failed to open, the graph stalled, or nodes reported errors
  kInterrupted = 130 // SIGINT
};

struct Args {
  std::string verb;
  std::vector<std::string> positional;
  std::vector<std::string> sets;          // --set NODE.PARAM=VALUE
  std::vector<std::string> plugin_paths;  // --plugin-path DIR
  std::map<std::string, std::string> options;  // --name value
  std::vector<std::string> flags;              // --name
  bool has_flag(const std::string& f) const;
  std::string option(const std::string& name, const std::string& fallback = "") const;
};

// Loads GRAPH (args.positional[0]), applies --set overrides and validates it. Prints errors; returns an exit code.
struct LoadedGraph {
  std::unique_ptr<runtime::PluginLoader> loader;
  runtime::ResolvedGraph graph;
};
int load_graph(const Args& args, LoadedGraph* out);

int run_verb(const Args& args);
int run_trials(const Args& args, int trials_per_combination);
int validate_verb(const Args& args);
int inspect_verb(const Args& args);
int dot_verb(const Args& args);
int bench_verb(const Args& args);

}  // namespace pushflow::cli
