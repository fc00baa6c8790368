#include "surface_codes/asset_path.h"

#include <filesystem>

namespace surface_codes {

std::string resolve_asset_path(const std::string& path) {
  const std::filesystem::path p(path);
  std::error_code error;
  if (p.empty() || p.is_absolute() || std::filesystem::exists(p, error)) return path;
  const std::filesystem::path in_tree = std::filesystem::path(PUSHFLOW_SURFACE_CODES_SOURCE_TREE) / p;
  return std::filesystem::exists(in_tree, error) ? in_tree.string() : path;
}

}  // namespace surface_codes
