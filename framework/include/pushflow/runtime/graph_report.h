#pragma once
// What a run reports: the end-of-run table, the JSON profile (--profile) and the Chrome trace-event file (--trace,
// opens in Perfetto or chrome://tracing; queue wait and compute are separate rows per node).

#include <pushflow/runtime/executor.h>

#include <ostream>
#include <string>

namespace pushflow::runtime {

void print_report_table(const RunReport& report, std::ostream& out);
Status write_profile_json(const RunReport& report, const std::string& path);
Status write_trace_json(const RunReport& report, const std::string& path);

}  // namespace pushflow::runtime
