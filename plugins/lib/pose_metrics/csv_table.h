#pragma once
// Reading the small comma-separated tables of this library (BOP results, box records).

#include <pushflow/status.h>

#include <cmath>
#include <functional>
#include <istream>
#include <limits>
#include <string>
#include <vector>

namespace pushflow::pose_metrics {

// Reads a table whose first non-blank line must be exactly `header`. Every later non-blank line is split at commas
// and handed to `row` with its 1-based line number; a trailing '\r' is dropped first. Returns the first error: a
// wrong or missing header, or what `row` returned. Errors name `source` (e.g. the quoted file path) and the line.
Status read_csv_table(std::istream& in, const std::string& source, const std::string& header,
                      const std::function<Status(int line_no, const std::vector<std::string>& fields)>& row);

// An id read as a number (scene, image, object): true and `id` set when `v` is a whole number in int's range (the
// cast of any other double to int is undefined).
inline bool integer_id(double v, int* id) {
  if (!(v == std::floor(v) && v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max()))
    return false;
  *id = static_cast<int>(v);
  return true;
}

}  // namespace pushflow::pose_metrics
