#pragma once
// Where a model or code file named in a graph is found.

#include <string>

namespace surface_codes {

// An absolute path, or a relative one that exists from the working directory, is returned as is; otherwise, a
// relative path that exists under the source tree this library was built from (where the shipped assets live) is
// returned resolved there; otherwise the path is returned unchanged (and opening it reports it).
std::string resolve_asset_path(const std::string& path);

}  // namespace surface_codes
