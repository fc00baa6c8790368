#include "csv_table.h"

#include <sstream>

namespace pushflow::pose_metrics {

Status read_csv_table(std::istream& in, const std::string& source, const std::string& header,
                      const std::function<Status(int line_no, const std::vector<std::string>& fields)>& row) {
  std::string line;
  int line_no = 0;
  bool have_header = false;
  std::vector<std::string> fields;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!have_header) {
      PF_CHECK(line == header) << source << " line " << line_no << ": expected the header '" << header << "', got '"
                               << line << "'";
      have_header = true;
      continue;
    }
    fields.clear();
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) fields.push_back(field);
    PF_RETURN_IF_ERROR(row(line_no, fields));
  }
  PF_CHECK(have_header) << source << ": empty file (no header)";
  return Status::Ok();
}

}  // namespace pushflow::pose_metrics
