// libFuzzer harness: command-line overrides (`--set NODE.param=VALUE`, NODE.plugin=NAME, NODE.PORT.FIELD=VALUE,
// executor.FIELD=VALUE), each line of the input one override, applied by apply_override to a fixed graph and then
// checked by validate_graph (which parses and range-checks the values, param_parse.cpp). Whatever the lines, both
// return a Status, and an error names the override.
#include "fuzz_util.h"

#include <pushflow/runtime/graph_file.h>
#include <pushflow/runtime/validator.h>

#include <sstream>

using namespace pushflow::runtime;

namespace {

// A graph with parameters of every kind the shipped plugins bind (numbers, integers, choices, required ones) and
// inputs of every policy.
const char kGraph[] = R"pb(
  executor { clock: SIM duration_s: 1 seed: 7 }
  node { name: "src" plugin: "scalar_source" param { key: "rate_hz" value: "100" } }
  node { name: "double" plugin: "scalar_relay" input { port: "in" from: "src.out" } }
  node {
    name: "rec" plugin: "test_recorder" param { key: "path" value: "/dev/null" }
    input { port: "a" from: "double.out" policy: LATEST_BEFORE }
  }
  node {
    name: "sampler" plugin: "test_sampler" param { key: "mode" value: "sum" }
    input { port: "drive" from: "src.out" } input { port: "held" from: "double.out" }
    input { port: "smooth" from: "double.out" }
  }
)pb";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static PluginLoader loader({PUSHFLOW_FUZZ_PLUGIN_DIR, PUSHFLOW_FUZZ_TEST_PLUGIN_DIR});
  GraphFile file;
  PUSHFLOW_FUZZ_CHECK(parse_graph_text(kGraph, "base.pbtxt", &file).ok());

  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  std::string line;
  for (int n = 0; n < 16 && std::getline(lines, line); ++n) {
    const pushflow::Status status = apply_override(line, &file);
    if (!status.ok()) {
      PUSHFLOW_FUZZ_CHECK(status.message().find("--set ") != std::string::npos);
      return 0;
    }
  }
  ResolvedGraph resolved;
  const pushflow::Status valid = validate_graph(file, loader, &resolved);
  if (!valid.ok()) PUSHFLOW_FUZZ_CHECK(!valid.message().empty());
  return 0;
}
