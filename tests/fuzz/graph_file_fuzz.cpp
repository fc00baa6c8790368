// libFuzzer harness: graph files, read by load_graph_file (protobuf text format, with `extends` overlays) and
// checked by validate_graph against real plugins (scalar_source, scalar_relay, pose_error, pose_switch and the test
// doubles of tests/plugins, built into this build's plugin folders). Whatever the text, both return a Status; an
// error names the file; a graph that validates has a resolved node per node of the file.
#include "fuzz_util.h"

#include <pushflow/runtime/graph_file.h>
#include <pushflow/runtime/validator.h>

using namespace pushflow::runtime;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static PluginLoader loader({PUSHFLOW_FUZZ_PLUGIN_DIR, PUSHFLOW_FUZZ_TEST_PLUGIN_DIR});
  const std::string& path = pushflow::fuzz::write_scratch(data, size, ".pbtxt");
  GraphFile file;
  const pushflow::Status loaded = load_graph_file(path, &file);
  if (!loaded.ok()) {
    PUSHFLOW_FUZZ_CHECK(!loaded.message().empty());
    return 0;
  }
  ResolvedGraph resolved;
  const pushflow::Status valid = validate_graph(file, loader, &resolved);
  if (!valid.ok()) {
    PUSHFLOW_FUZZ_CHECK(!valid.message().empty());
    return 0;
  }
  PUSHFLOW_FUZZ_CHECK(static_cast<int>(resolved.nodes.size()) == file.graph.node_size());
  return 0;
}
