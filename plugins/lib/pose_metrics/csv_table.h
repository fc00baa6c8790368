#pragma once
// Reading the small comma-separated tables of this library (BOP results, box records).

#include <pushflow/status.h>

#include <functional>
#include <istream>
#include <string>
#include <vector>

namespace pushflow::pose_metrics {

// Reads a table whose first non-blank line must be exactly `header`. Every later non-blank line is split at commas
// and handed to `row` with its 1-based line number; a trailing '\r' is dropped first. Returns the first error: a
// wrong or missing header, or what `row` returned. Errors name `source` (e.g. the quoted file path) and the line.
Status read_csv_table(std::istream& in, const std::string& source, const std::string& header,
                      const std::function<Status(int line_no, const std::vector<std::string>& fields)>& row);

}  // namespace pushflow::pose_metrics
