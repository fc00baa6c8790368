// Each plugin README's port and parameter tables are the ones `pushflow inspect NAME --markdown` prints: the block
// between the marker lines below, in plugins/GROUP/NAME/README.md. tools/update_plugin_readmes.sh rewrites the blocks.
// READMEs without the markers are not checked (yet).
#include "test_util.h"

#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <utility>

namespace pushflow::testing {
namespace {

namespace fs = std::filesystem;

const std::string kBegin = "<!-- pushflow inspect --markdown begin -->\n";
const std::string kEnd = "<!-- pushflow inspect --markdown end -->\n";

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs a shell command; its exit code and stdout.
std::pair<int, std::string> run(const std::string& command) {
  const std::string out = temp_path("plugin_readme_out");
  const int status = std::system((command + " > " + out).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out)};
}

// Where a whole line `line` (without its newline) starts at or after `from`, or npos.
size_t find_line(const std::string& text, const std::string& line, size_t from) {
  for (size_t at = text.find(line, from); at != std::string::npos; at = text.find(line, at + 1)) {
    const size_t after = at + line.size();
    if ((at == 0 || text[at - 1] == '\n') && (after == text.size() || text[after] == '\n')) return at;
  }
  return std::string::npos;
}

// The text between the marker lines, nullopt without a begin marker; an unclosed block is an error.
std::optional<std::string> marked_block(const std::string& readme, std::string* error) {
  const std::string begin_line = kBegin.substr(0, kBegin.size() - 1), end_line = kEnd.substr(0, kEnd.size() - 1);
  const size_t begin = find_line(readme, begin_line, 0);
  if (begin == std::string::npos) return std::nullopt;
  const size_t first = std::min(readme.size(), begin + kBegin.size());
  const size_t end = find_line(readme, end_line, first);
  if (end == std::string::npos) {
    *error = "a begin marker without an end marker";
    return std::nullopt;
  }
  return readme.substr(first, end - first);
}

std::string inspect_markdown(const std::string& plugin) {
  const auto [rc, out] = run(std::string(PUSHFLOW_BIN) + " inspect " + plugin + " --markdown");
  EXPECT_EQ(rc, 0) << "pushflow inspect " << plugin << " --markdown";
  return out;
}

TEST(PluginReadme, MarkedBlockIsTheTextBetweenTheMarkerLines) {
  std::string error;
  EXPECT_EQ(marked_block("intro\n" + kBegin + "a\nb\n" + kEnd + "outro\n", &error), "a\nb\n");
  EXPECT_EQ(marked_block(kBegin + kEnd, &error), "");
  EXPECT_EQ(marked_block("no markers here\n", &error), std::nullopt);
  EXPECT_TRUE(error.empty());
  EXPECT_EQ(marked_block("intro\n" + kBegin + "a\n", &error), std::nullopt);
  EXPECT_EQ(error, "a begin marker without an end marker");
}

TEST(PluginReadme, EveryMarkedReadmeHoldsTheInspectTables) {
  int checked = 0;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(PUSHFLOW_SOURCE_DIR) / "plugins")) {
    if (!entry.is_directory() || !fs::exists(entry.path() / "plugin.cpp")) continue;  // a plugin's folder
    const fs::path readme = entry.path() / "README.md";
    if (!fs::exists(readme)) continue;
    std::string error;
    const std::optional<std::string> block = marked_block(read_file(readme), &error);
    EXPECT_TRUE(error.empty()) << readme << ": " << error;
    if (!block) continue;
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(*block, inspect_markdown(name))
        << readme << ": the tables differ from `pushflow inspect " << name
        << " --markdown`; regenerate them with tools/update_plugin_readmes.sh";
    ++checked;
  }
  std::cout << checked << " plugin READMEs with marked tables checked\n";
}

// The script replaces the marked block and nothing else, and leaves a README without markers as it is.
TEST(PluginReadme, UpdateScriptRewritesOnlyTheMarkedBlock) {
  const fs::path dir = temp_path("plugin_readmes");
  fs::remove_all(dir);
  fs::create_directories(dir / "scalar_relay");
  fs::create_directories(dir / "scalar_source");
  const fs::path marked = dir / "scalar_relay" / "README.md", unmarked = dir / "scalar_source" / "README.md";
  std::ofstream(marked) << "# scalar_relay\n\nintro\n" << kBegin << "| stale | table |\n" << kEnd << "\noutro\n";
  std::ofstream(unmarked) << "# scalar_source\n\nno markers\n";
  const std::string script = std::string(PUSHFLOW_SOURCE_DIR) + "/tools/update_plugin_readmes.sh";
  const auto [rc, out] = run("PUSHFLOW=" + std::string(PUSHFLOW_BIN) + " " + script + " " + marked.string() + " " +
                             unmarked.string());
  ASSERT_EQ(rc, 0) << out;
  EXPECT_EQ(read_file(marked),
            "# scalar_relay\n\nintro\n" + kBegin + inspect_markdown("scalar_relay") + kEnd + "\noutro\n");
  EXPECT_EQ(read_file(unmarked), "# scalar_source\n\nno markers\n");
  EXPECT_NE(out.find("updated " + marked.string()), std::string::npos) << out;
  // A second run finds nothing to change.
  EXPECT_EQ(run("PUSHFLOW=" + std::string(PUSHFLOW_BIN) + " " + script + " " + marked.string()).second, "");
}

}  // namespace
}  // namespace pushflow::testing
