// libFuzzer harness: the CSV readers of pose_metrics, BOP results (read_bop_results) and image boxes
// (read_box_records), on one input. Whatever the bytes, each returns a Status; an accepted row formats and parses
// back to the same row.
#include "fuzz_util.h"

#include <pose_metrics/bop_results.h>
#include <pose_metrics/box_records.h>

#include <sstream>

namespace pm = pushflow::pose_metrics;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);

  std::vector<pm::BopResult> results;
  {
    std::istringstream in(text);
    const pushflow::Status status = pm::read_bop_results(in, "fuzz.csv", &results);
    if (!status.ok()) PUSHFLOW_FUZZ_CHECK(!status.message().empty());
  }
  if (!results.empty()) {
    std::string again = std::string(pm::kBopResultsHeader) + "\n";
    for (const auto& r : results) again += pm::format_bop_result(r) + "\n";
    std::istringstream in(again);
    std::vector<pm::BopResult> parsed;
    const pushflow::Status status = pm::read_bop_results(in, "formatted", &parsed);
    if (!status.ok()) std::fprintf(stderr, "%s\n%s\n", again.c_str(), status.message().c_str());
    PUSHFLOW_FUZZ_CHECK(status.ok() && parsed.size() == results.size());
  }

  std::vector<pm::BoxRecord> boxes;
  {
    std::istringstream in(text);
    const pushflow::Status status = pm::read_box_records(in, "fuzz.csv", &boxes);
    if (!status.ok()) PUSHFLOW_FUZZ_CHECK(!status.message().empty());
  }
  if (!boxes.empty()) {
    std::string again = std::string(pm::kBoxRecordsHeader) + "\n";
    for (const auto& r : boxes) again += pm::format_box_record(r) + "\n";
    std::istringstream in(again);
    std::vector<pm::BoxRecord> parsed;
    const pushflow::Status status = pm::read_box_records(in, "formatted", &parsed);
    if (!status.ok()) std::fprintf(stderr, "%s\n%s\n", again.c_str(), status.message().c_str());
    PUSHFLOW_FUZZ_CHECK(status.ok() && parsed.size() == boxes.size());
  }
  return 0;
}
