// pushflow: run, check, inspect and draw dataflow graphs of vision-guided pushing plugins.
#include "cli.h"

#include <tool_cli.h>

#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <new>

namespace {

using pushflow::tool_cli::Integer;
using pushflow::tool_cli::Number;

const char* kHelp = R"(usage: pushflow VERB [options]

verbs:
  run GRAPH        run a graph; prints a latency table at the end
  validate GRAPH   check a graph against its plugins without running it
  inspect [PLUGIN] list plugins, or show one plugin's ports and parameters
  dot GRAPH        write the graph as Graphviz dot
  bench            measure the executor's per-hop cost against raw oneTBB)";

const char* kExitCodes = R"(exit codes: 0 ok, 1 bad command line (also an output file that cannot be written),
            2 invalid graph or plugin, 3 run failed (open error, stall, node errors) or out of memory,
            130 stopped by SIGINT (Ctrl-C), 143 stopped by SIGTERM)";

const char* kVerbFooter = "common options: --set, --plugin-path, --log-level (see pushflow --help)";

CLI::App* add_verb(CLI::App* app, const char* name, const std::string& description) {
  CLI::App* verb = app->add_subcommand(name, description);
  verb->fallthrough();  // the common options belong to the main app, and may follow the verb
  verb->footer(kVerbFooter);
  verb->set_help_flag("-h,--help", "this text");  // again, now in the verb's "options" group
  return verb;
}

void add_target(CLI::App* verb, std::string* target, const char* name) {
  verb->add_option(name, *target)->option_text(name);
}

int run_verb_named(const pushflow::cli::Args& args) {
  using namespace pushflow::cli;
  if (args.verb == "run") return run_verb(args);
  if (args.verb == "validate") return validate_verb(args);
  if (args.verb == "inspect") return inspect_verb(args);
  if (args.verb == "dot") return dot_verb(args);
  return bench_verb(args);
}

// Memory running out anywhere outside a node's calls (the executor turns those into node errors) ends the verb with
// a message and exit 3, not an abort. Nothing is allocated on the way out.
int run_guarded(const pushflow::cli::Args& args) {
  try {
    return run_verb_named(args);
  } catch (const std::bad_alloc&) {
    std::fputs("pushflow: out of memory\n", stderr);
    return pushflow::cli::kRunFailed;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pushflow::cli;
  Args args;
  CLI::App app{"", "pushflow"};
  pushflow::tool_cli::configure(&app, kHelp, kExitCodes);
  app.option_defaults()->group("common options (before or after the verb)");
  app.set_help_flag("-h,--help", "help for pushflow or for one verb (pushflow VERB --help)");
  app.add_option("--set", args.sets,
                 "override a parameter (also NODE.plugin=NAME, executor.FIELD=VALUE); repeatable")
      ->option_text("NODE.PARAM=VALUE")
      ->allow_extra_args(false)
      ->take_all();
  app.add_option("--plugin-path", args.plugin_paths,
                 "search DIR for plugins first; repeatable (also $PUSHFLOW_PLUGIN_PATH)")
      ->option_text("DIR")
      ->allow_extra_args(false)
      ->take_all();
  app.add_option("--log-level", args.log_level, "trace, debug, info (default), warn, error, off")
      ->option_text("LEVEL")
      ->transform(pushflow::tool_cli::OneOf({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.option_defaults()->group("options");  // the verbs' own options

  CLI::App* run = add_verb(&app, "run", R"(usage: pushflow run GRAPH [--set NODE.PARAM=VALUE]... [options]

Runs GRAPH until its duration, the end of its streams, a node's stop request, Ctrl-C (SIGINT) or SIGTERM. On a
signal, queued work is drained and the table, --profile and --trace are still written (exit 130 for SIGINT, 143 for
SIGTERM); a second signal exits at once. Output files are checked before the run: a folder that does not exist or
cannot be written is a command-line error (exit 1).

With --trials N: trial k of every combination runs with seed executor.seed + k (the graph's, or --set
executor.seed=S); --duration, --no-profile and --set apply to every trial. A --set of a swept parameter fixes that
sweep to the value given (said on stderr); one that names only some keys of a sweep must give one of its values.
--quiet drops the per-trial progress lines, not the summary tables. --profile and --trace are refused: run one trial
alone for them. A metric a trial did not record counts under "missing", not in the mean. On SIGINT or SIGTERM the
finished trials are kept, the tables and --trials-json written, then the exit code is 130 or 143.)");
  add_target(run, &args.target, "GRAPH");
  run->add_option("--duration", args.duration_s, "override executor.duration_s (0: until every source has finished)")
      ->option_text("S")
      ->transform(Number(0.0));
  run->add_option("--profile", args.profile_path,
                  "write the profile (per-node histograms, edges, drops, latency) as JSON")
      ->option_text("FILE");
  run->add_option("--trace", args.trace_path, "write a Chrome trace-event file (Perfetto, chrome://tracing)")
      ->option_text("FILE");
  run->add_flag("--no-profile", args.no_profile, "turn profiling off (invocation counts only)");
  run->add_flag("--quiet", args.quiet, "no table and no progress (with --trials: no progress, still the tables)");
  run->add_option("--trials", args.trials,
                  "run N trials (seeds seed..seed+N-1) for every combination of the graph's experiment sweeps, and\n"
                  "report the figures nodes record (mean, std, min, max); with a progress bar")
      ->option_text("N")
      ->transform(Integer(1, 1000000));
  run->add_option("--trials-json", args.trials_json_path, "also write every trial and the summaries as JSON")
      ->option_text("FILE");

  CLI::App* validate = add_verb(&app, "validate", R"(usage: pushflow validate GRAPH [--set NODE.PARAM=VALUE]...

Checks GRAPH against the plugins' contracts; every error names file:line, node and port or parameter.)");
  add_target(validate, &args.target, "GRAPH");

  CLI::App* inspect = add_verb(&app, "inspect", R"(usage: pushflow inspect [PLUGIN] [--markdown]

Without PLUGIN, lists the plugins on the search path. With PLUGIN, shows its ports, types and parameters (defaults,
ranges, docs).)");
  add_target(inspect, &args.target, "PLUGIN");
  inspect->add_flag("--markdown", args.markdown,
                    "print PLUGIN's port and parameter tables as Markdown (as in plugins/PLUGIN/README.md)");

  CLI::App* dot = add_verb(&app, "dot", R"(usage: pushflow dot GRAPH [-o FILE]

Writes GRAPH as Graphviz dot (stdout by default); render with `dot -Tpng`.)");
  add_target(dot, &args.target, "GRAPH");
  dot->add_option("-o", args.out_path, "write to FILE instead of stdout")->option_text("FILE");

  CLI::App* bench = add_verb(&app, "bench", R"(usage: pushflow bench [--messages N] [--repeats R]

A 5-node serial chain: throughput per message-hop and one-message latency, with profiling off and on, and the same
chain on raw oneTBB flow graph in the same run. The last line is `ratio to raw oneTBB: X.XX` (per-hop cost,
alignment and profiling on).)");
  bench->add_option("--messages", args.messages, "messages per throughput run (default 200000)")
      ->option_text("N")
      ->transform(Integer<int64_t>(1, 1000000000));
  bench->add_option("--repeats", args.repeats, "interleaved throughput runs; the medians are reported (default 3)")
      ->option_text("R")
      ->transform(Integer(1, 1000));

  const auto is_verb = [&app](const char* name) {
    for (const CLI::App* verb : app.get_subcommands([](const CLI::App*) { return true; }))
      if (verb->get_name() == name) return true;
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !is_verb(argv[1])) {
    std::cerr << "pushflow: unknown verb '" << argv[1] << "'; see pushflow --help\n";
    return kUsage;
  }
  if (const int rc = pushflow::tool_cli::parse(&app, "pushflow", argc, argv); rc >= 0) return rc;
  for (CLI::App* verb : app.get_subcommands()) args.verb = verb->get_name();
  if (args.verb.empty()) {
    std::cout << app.help();
    return kUsage;
  }
  spdlog::set_level(spdlog::level::from_str(args.log_level));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
  return run_guarded(args);
}
