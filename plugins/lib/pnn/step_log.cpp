#include "pnn/step_log.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace pushflow::pnn {
namespace {

constexpr int kColumns = 15;

// Splits one CSV line on commas (the step log has no quoting).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream stream(line);
  while (std::getline(stream, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

bool parse_double(const std::string& text, double* v) {
  const char* begin = text.c_str();
  char* end = nullptr;
  *v = std::strtod(begin, &end);
  while (end && (*end == ' ' || *end == '\r')) ++end;
  return end != begin && end && *end == '\0' && std::isfinite(*v);
}

struct Row {
  std::string episode;
  double t_s = 0;
  Eigen::Matrix<float, kStateDim, 1> state;
  Eigen::Vector2f control;
};

void flush(std::vector<Row>* run, std::vector<Trajectory>* out) {
  if (run->size() >= 2) {
    Trajectory t;
    t.episode = run->front().episode;
    t.states.resize(kStateDim, static_cast<Eigen::Index>(run->size()));
    t.controls.resize(kControlDim, static_cast<Eigen::Index>(run->size()));
    for (size_t i = 0; i < run->size(); ++i) {
      t.t_s.push_back((*run)[i].t_s);
      t.states.col(static_cast<Eigen::Index>(i)) = (*run)[i].state;
      t.controls.col(static_cast<Eigen::Index>(i)) = (*run)[i].control;
    }
    out->push_back(std::move(t));
  }
  run->clear();
}

Status read_one(const std::string& path, double dt_s, std::vector<Trajectory>* trajectories) {
  std::ifstream in(path);
  if (!in) return Status::Error("cannot open step log '" + path + "'");
  std::string line;
  if (!std::getline(in, line)) return Status::Error("step log '" + path + "' is empty");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != kStepLogHeader) {
    return Status::Error("step log '" + path + "' line 1: header must be '" + std::string(kStepLogHeader) +
                         "', found '" + line + "'");
  }
  std::vector<Row> run;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> fields = split(line);
    if (static_cast<int>(fields.size()) != kColumns) {
      return StatusBuilder() << "step log '" << path << "' line " << line_number << ": " << fields.size()
                             << " fields, expected " << kColumns;
    }
    Row row;
    row.episode = path + ":" + fields[0];
    double values[kColumns - 1];
    for (int c = 1; c < kColumns; ++c) {
      if (!parse_double(fields[static_cast<size_t>(c)], &values[c - 1])) {
        return StatusBuilder() << "step log '" << path << "' line " << line_number << " column " << c + 1
                               << ": '" << fields[static_cast<size_t>(c)] << "' is not a finite number";
      }
    }
    row.t_s = values[0];
    for (int i = 0; i < kStateDim; ++i) row.state(i) = static_cast<float>(values[1 + i]);
    row.control << static_cast<float>(values[12]), static_cast<float>(values[13]);
    const bool continues = !run.empty() && run.back().episode == row.episode &&
                           std::abs(row.t_s - run.back().t_s - dt_s) <= 0.25 * dt_s;
    if (!continues) flush(&run, trajectories);
    run.push_back(std::move(row));
  }
  flush(&run, trajectories);
  return Status::Ok();
}

}  // namespace

Status read_step_logs(const std::vector<std::string>& paths, double dt_s, std::vector<Trajectory>* trajectories) {
  if (!(dt_s > 0)) return Status::Error("step log dt_s must be positive");
  for (const std::string& path : paths) PF_RETURN_IF_ERROR(read_one(path, dt_s, trajectories));
  return Status::Ok();
}

Transitions transitions_of(const std::vector<Trajectory>& trajectories) {
  Eigen::Index count = 0;
  for (const Trajectory& t : trajectories) count += t.steps() - 1;
  Transitions out;
  out.states.resize(kStateDim, count);
  out.controls.resize(kControlDim, count);
  out.next_states.resize(kStateDim, count);
  Eigen::Index k = 0;
  for (const Trajectory& t : trajectories) {
    const Eigen::Index n = t.steps() - 1;
    out.states.middleCols(k, n) = t.states.leftCols(n);
    out.controls.middleCols(k, n) = t.controls.leftCols(n);
    out.next_states.middleCols(k, n) = t.states.rightCols(n);
    k += n;
  }
  return out;
}

Status StepLogWriter::open(const std::string& path) {
  path_ = path;
  out_.open(path, std::ios::trunc);
  if (!out_) return Status::Error("cannot write step log '" + path + "'");
  out_ << kStepLogHeader << '\n';
  out_.precision(7);
  return Status::Ok();
}

void StepLogWriter::write(const std::string& episode, double t_s, const Eigen::Matrix<float, kStateDim, 1>& state,
                          float u_v, float u_w) {
  out_ << episode << ',' << t_s;
  for (int i = 0; i < kStateDim; ++i) out_ << ',' << state(i);
  out_ << ',' << u_v << ',' << u_w << '\n';
}

Status StepLogWriter::close() {
  out_.close();
  if (out_.fail()) return Status::Error("writing step log '" + path_ + "' failed");
  return Status::Ok();
}

}  // namespace pushflow::pnn
