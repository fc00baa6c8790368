// pushflow: run, check, inspect and draw dataflow graphs of vision-guided pushing plugins.
#include "cli.h"

#include <spdlog/spdlog.h>

#include <iostream>
#include <set>

namespace {

const char* kHelp = R"(usage: pushflow VERB [options]

verbs:
  run GRAPH        run a graph; prints a latency table at the end
  validate GRAPH   check a graph against its plugins without running it
  inspect [PLUGIN] list plugins, or show one plugin's ports and parameters
  dot GRAPH        write the graph as Graphviz dot
  bench            measure the executor's per-hop cost against raw oneTBB

common options:
  --set NODE.PARAM=VALUE   override a parameter (also NODE.plugin=NAME, executor.FIELD=VALUE); repeatable
  --plugin-path DIR        search DIR for plugins first; repeatable (also $PUSHFLOW_PLUGIN_PATH)
  --log-level LEVEL        trace, debug, info (default), warn, error, off
  --help                   help for pushflow or for one verb

exit codes: 0 ok, 1 bad command line, 2 invalid graph or plugin, 3 run failed (open error, stall, node errors),
            130 interrupted
)";

const char* verb_help(const std::string& verb) {
  if (verb == "run")
    return R"(usage: pushflow run GRAPH [--set NODE.PARAM=VALUE]... [options]

Runs GRAPH until its duration, the end of its streams, a node's stop request or Ctrl-C (queued work is drained).
  --duration S       override executor.duration_s
  --profile FILE     write the profile (per-node histograms, edges, drops, latency) as JSON
  --trace FILE       write a Chrome trace-event file (Perfetto, chrome://tracing)
  --no-profile       turn profiling off (invocation counts only)
  --quiet            no table and no progress
  --trials N         run N trials (seeds seed..seed+N-1) for every combination of the graph's experiment sweeps, and
                     report the figures nodes record (mean, std, min, max); with a progress bar
  --trials-json FILE also write every trial and the summaries as JSON
)";
  if (verb == "validate")
    return "usage: pushflow validate GRAPH [--set NODE.PARAM=VALUE]...\n\nChecks GRAPH against the plugins' "
           "contracts; every error names file:line, node and port or parameter.\n";
  if (verb == "inspect")
    return "usage: pushflow inspect [PLUGIN]\n\nWithout PLUGIN, lists the plugins on the search path. With PLUGIN, "
           "shows its ports, types and parameters (defaults, ranges, docs).\n";
  if (verb == "dot")
    return "usage: pushflow dot GRAPH [-o FILE]\n\nWrites GRAPH as Graphviz dot (stdout by default); render with "
           "`dot -Tpng`.\n";
  if (verb == "bench")
    return R"(usage: pushflow bench [--messages N] [--repeats R]

A 5-node serial chain: throughput per message-hop and one-message latency, with profiling off and on, and the same
chain on raw oneTBB flow graph in the same run. The last line is `ratio to raw oneTBB: X.XX` (per-hop cost,
alignment and profiling on).
)";
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pushflow::cli;
  Args args;
  const std::set<std::string> with_value = {"--duration", "--profile", "--trace", "--messages", "--repeats", "-o",
                                             "--trials", "--trials-json"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const std::string& name) -> const char* {
      if (i + 1 >= argc) {
        std::cerr << "pushflow: " << name << " needs a value\n";
        std::exit(kUsage);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      args.flags.push_back("--help");
    } else if (a == "--set") {
      args.sets.push_back(value(a));
    } else if (a == "--plugin-path") {
      args.plugin_paths.push_back(value(a));
    } else if (a == "--log-level") {
      args.options[a] = value(a);
    } else if (with_value.count(a)) {
      args.options[a] = value(a);
    } else if (a.rfind("-", 0) == 0 && a.size() > 1) {
      args.flags.push_back(a);
    } else if (args.verb.empty()) {
      args.verb = a;
    } else {
      args.positional.push_back(a);
    }
  }
  if (args.verb.empty()) {
    std::cout << kHelp;
    return args.has_flag("--help") ? kOk : kUsage;
  }
  if (args.has_flag("--help")) {
    const char* help = verb_help(args.verb);
    std::cout << (help ? help : kHelp);
    return help ? kOk : kUsage;
  }
  const std::string level = args.option("--log-level", "info");
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    std::cerr << "pushflow: unknown --log-level '" << level << "' (trace, debug, info, warn, error, off)\n";
    return kUsage;
  }
  spdlog::set_level(parsed);
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
  const std::set<std::string> known_flags = {"--help", "--no-profile", "--quiet"};
  for (const auto& f : args.flags) {
    if (!known_flags.count(f)) {
      std::cerr << "pushflow: unknown option '" << f << "'; see pushflow " << args.verb << " --help\n";
      return kUsage;
    }
  }
  if (args.verb == "run") return run_verb(args);
  if (args.verb == "validate") return validate_verb(args);
  if (args.verb == "inspect") return inspect_verb(args);
  if (args.verb == "dot") return dot_verb(args);
  if (args.verb == "bench") return bench_verb(args);
  std::cerr << "pushflow: unknown verb '" << args.verb << "'\n" << kHelp;
  return kUsage;
}
