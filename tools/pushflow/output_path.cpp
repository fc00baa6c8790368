#include "cli.h"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <system_error>

namespace pushflow::cli {
namespace {

// Why a file could not be written at path (created or replaced), or "" if it can.
std::string why_not_writable(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path file(path);
  if (fs::is_directory(file, ec)) return "is a folder, not a file";
  const fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  if (!fs::exists(folder, ec)) return "folder " + folder.string() + " does not exist";
  if (!fs::is_directory(folder, ec)) return folder.string() + " is not a folder";
  if (fs::exists(file, ec)) {
    if (access(path.c_str(), W_OK) != 0) return "the file is not writable";
  } else if (access(folder.c_str(), W_OK | X_OK) != 0) {
    return "folder " + folder.string() + " is not writable";
  }
  return "";
}

}  // namespace

int check_output_paths(const std::string& verb, const std::vector<std::pair<std::string, std::string>>& flag_paths) {
  for (const auto& [flag, path] : flag_paths) {
    if (path.empty()) continue;
    if (const std::string why = why_not_writable(path); !why.empty()) {
      std::cerr << "pushflow " << verb << ": " << flag << " " << path << ": " << why << "\n";
      return kUsage;
    }
  }
  return kOk;
}

}  // namespace pushflow::cli
