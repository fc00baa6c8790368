#pragma once
// Test-only helpers for the tests of the plugins that run a network from a model card (zebrapose, cnn_detector) and
// of model_card itself: temporary folders, whole-file reads and writes, a fixture card with fields replaced, and the
// float32 .bin files the fixture scripts (test_assets/make_fixture.py) write. Header-only; uses gtest's assertions,
// so include it from tests only.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace pushflow::model_card::testing {

// The bytes of the file at `path`; a file that cannot be opened fails the test (and gives "").
inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Writes `bytes` to `path` (replacing it); a failed write fails the test.
inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  ASSERT_TRUE(out.good()) << path;
}

// `count` float32 values (native byte order, as numpy's tofile() writes them) from the file at `path`. A size other
// than count * 4 bytes fails the test; the values not in the file are then 0.
inline std::vector<float> read_f32_file(const std::string& path, size_t count) {
  const std::string bytes = read_bytes(path);
  std::vector<float> values(count, 0.0f);
  EXPECT_EQ(bytes.size(), count * sizeof(float)) << path;
  std::memcpy(values.data(), bytes.data(), std::min(bytes.size(), count * sizeof(float)));
  return values;
}

// A folder of its own under the system's temporary folder (named after `name` and the process), removed at the end.
struct TempDir {
  explicit TempDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             ("pushflow_test_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path / name).string(); }
  std::filesystem::path path;
};

// The card at `card_path` with some fields replaced (`field: value` lines; fields it does not set are appended),
// written to `dir` as card.model.pbtxt; its onnx_file line, unless replaced, names `onnx_path` (absolute, so the card
// works from `dir`). Returns the written card's path.
inline std::string write_card(const TempDir& dir, const std::string& card_path, const std::string& onnx_path,
                              const std::map<std::string, std::string>& fields) {
  std::istringstream in(read_bytes(card_path));
  std::ostringstream out;
  std::set<std::string> replaced;
  for (std::string line; std::getline(in, line);) {
    const std::string field = line.substr(0, line.find(':'));
    if (const auto it = fields.find(field); it != fields.end()) {
      line = field + ": " + it->second;
      replaced.insert(field);
    } else if (field == "onnx_file") {
      line = "onnx_file: \"" + onnx_path + "\"";
    }
    out << line << "\n";
  }
  for (const auto& [field, value] : fields) {
    if (!replaced.count(field)) out << field << ": " << value << "\n";
  }
  const std::string path = dir.file("card.model.pbtxt");
  write_bytes(path, out.str());
  return path;
}

}  // namespace pushflow::model_card::testing
