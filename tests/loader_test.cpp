// The plugin loader: search path order, missing libraries, ABI mismatch, libraries that are no plugin.
#include "test_util.h"

#include <cstdlib>

namespace pushflow::testing {
namespace {

TEST(PluginLoader, LoadsAPluginAndReadsItsContract) {
  runtime::PluginLoader loader(test_search_path());
  const runtime::LoadedPlugin* p = nullptr;
  ASSERT_TRUE(loader.load("scalar_relay", &p).ok());
  EXPECT_NE(p->path().find("libpushflow_scalar_relay.so"), std::string::npos);
  const auto node = p->create();
  ASSERT_EQ(node->contract().inputs.size(), 1u);
  EXPECT_EQ(node->contract().inputs[0].type.name, "pushflow.msg.Scalar");
  const runtime::LoadedPlugin* again = nullptr;
  ASSERT_TRUE(loader.load("scalar_relay", &again).ok());
  EXPECT_EQ(p, again);  // loaded once
}

TEST(PluginLoader, MissingLibraryNamesTheFileTheFoldersAndWhatIsAvailable) {
  runtime::PluginLoader loader({PUSHFLOW_TEST_PLUGIN_DIR});
  const runtime::LoadedPlugin* p = nullptr;
  const Status s = loader.load("absent", &p);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no libpushflow_absent.so in " PUSHFLOW_TEST_PLUGIN_DIR), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("test_recorder"), std::string::npos) << s.message();
}

TEST(PluginLoader, AbiMismatchNamesTheFileAndBothVersions) {
  runtime::PluginLoader loader(test_search_path());
  const runtime::LoadedPlugin* p = nullptr;
  const Status s = loader.load("test_wrong_abi", &p);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("libpushflow_test_wrong_abi.so) was built for plugin ABI version " +
                             std::to_string(kAbiVersion + 998) + ", but this pushflow has ABI version " +
                             std::to_string(kAbiVersion)),
            std::string::npos)
      << s.message();
}

TEST(PluginLoader, LibraryWithoutEntryPointIsRefused) {
  runtime::PluginLoader loader(test_search_path());
  const runtime::LoadedPlugin* p = nullptr;
  const Status s = loader.load("test_not_a_plugin", &p);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("is not a pushflow plugin"), std::string::npos) << s.message();
}

TEST(PluginLoader, SearchPathPutsGraphPathsFirstThenTheEnvironment) {
  ::setenv("PUSHFLOW_PLUGIN_PATH", "/env/a:/env/b", 1);
  const auto path = runtime::PluginLoader::default_search_path({"/graph/dir"});
  ASSERT_EQ(path.size(), 4u);
  EXPECT_EQ(path[0], "/graph/dir");
  EXPECT_EQ(path[1], "/env/a");
  EXPECT_EQ(path[2], "/env/b");
}

TEST(PluginLoader, ListsAvailablePlugins) {
  runtime::PluginLoader loader(test_search_path());
  const auto names = loader.available();
  for (const char* n : {"scalar_source", "scalar_relay", "test_recorder", "test_busy_relay"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

}  // namespace
}  // namespace pushflow::testing
