// test_wrong_abi (test double): claims an ABI version this SDK does not have.
#include <pushflow/pushflow.h>

extern "C" __attribute__((visibility("default"))) const pushflow::PluginEntry* pushflow_plugin_entry() {
  static const pushflow::PluginEntry entry{pushflow::kAbiVersion + 998, "Test double: wrong ABI", nullptr, nullptr};
  return &entry;
}
