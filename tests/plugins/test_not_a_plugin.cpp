// A shared library named like a plugin that exports no entry point (test double for the loader).
extern "C" int test_not_a_plugin_marker() { return 42; }
