#pragma once
// Running a graph a tool has written: the pushflow CLI beside the tool, and `pushflow run` with its log kept.
//
//   std::string error;
//   if (!graph_run::run(graph_run::pushflow_binary(override), "work/convert.pbtxt", "work/convert.log",
//                       "the conversion", &error))
//     fail(error);   // "the conversion failed (COMMAND): LAST LINE OF ITS LOG"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace pushflow::graph_run {

// The pushflow CLI beside the running tool, unless `override` names one.
inline std::string pushflow_binary(const std::string& override) {
  if (!override.empty()) return override;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("pushflow") : (self.parent_path() / "pushflow").string();
}

inline std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `pushflow run GRAPH --quiet`, its output into `log`. False with *error ("WHAT failed (COMMAND): the log's last
// line") when it fails.
inline bool run(const std::string& pushflow, const std::string& graph, const std::string& log, const std::string& what,
                std::string* error) {
  const std::string command =
      shell_quoted(pushflow) + " run " + shell_quoted(graph) + " --quiet > " + shell_quoted(log) + " 2>&1";
  if (std::system(command.c_str()) == 0) return true;
  std::ifstream in(log);
  std::string line, tail;
  while (std::getline(in, line)) tail = line;
  *error = what + " failed (" + command + "): " + tail;
  return false;
}

}  // namespace pushflow::graph_run
