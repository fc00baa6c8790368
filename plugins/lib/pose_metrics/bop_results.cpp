#include "pose_metrics/bop_results.h"

#include "csv_table.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace pushflow::pose_metrics {

const char kBopResultsHeader[] = "scene_id,im_id,obj_id,score,R,t,time";

BopResult BopResult::from_pose(int scene_id, int im_id, int obj_id, double score, const Eigen::Isometry3d& T_C_O_m,
                               double time_s) {
  BopResult r;
  r.scene_id = scene_id;
  r.im_id = im_id;
  r.obj_id = obj_id;
  r.score = score;
  r.R = T_C_O_m.linear();
  r.t_mm = 1000.0 * T_C_O_m.translation();
  r.time_s = time_s;
  return r;
}

Eigen::Isometry3d BopResult::pose_m() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = 1e-3 * t_mm;
  return T;
}

std::string format_bop_result(const BopResult& r) {
  std::ostringstream os;
  os << std::setprecision(std::numeric_limits<double>::max_digits10);
  os << r.scene_id << ',' << r.im_id << ',' << r.obj_id << ',' << r.score << ',';
  for (int i = 0; i < 9; ++i) os << (i ? " " : "") << r.R(i / 3, i % 3);
  os << ',';
  for (int i = 0; i < 3; ++i) os << (i ? " " : "") << r.t_mm(i);
  os << ',' << r.time_s;
  return os.str();
}

Status BopResultsWriter::open(const std::string& path) {
  path_ = path;
  out_.open(path, std::ios::trunc);
  PF_CHECK(out_.good()) << "cannot write BOP results file '" << path << "'";
  out_ << kBopResultsHeader << '\n';
  out_.flush();
  return Status::Ok();
}

Status BopResultsWriter::write(const BopResult& r) {
  PF_CHECK(out_.is_open()) << "BOP results writer used before open()";
  out_ << format_bop_result(r) << '\n';
  out_.flush();
  PF_CHECK(out_.good()) << "error while writing '" << path_ << "'";
  return Status::Ok();
}

Status BopResultsWriter::close() {
  if (!out_.is_open()) return Status::Ok();
  out_.close();
  PF_CHECK(!out_.fail()) << "error while closing '" << path_ << "'";
  return Status::Ok();
}

namespace {

bool parse_numbers(const std::string& field, int expected, double* out) {
  std::istringstream ss(field);
  for (int i = 0; i < expected; ++i) {
    if (!(ss >> out[i]) || !std::isfinite(out[i])) return false;
  }
  std::string rest;
  return !(ss >> rest);
}

}  // namespace

Status read_bop_results(std::istream& in, const std::string& source, std::vector<BopResult>* results) {
  results->clear();
  const auto read_row = [&](int line_no, const std::vector<std::string>& fields) -> Status {
    PF_CHECK(fields.size() == 7) << source << " line " << line_no << ": expected 7 comma-separated fields, got "
                                 << fields.size();
    BopResult r;
    double ids[4] = {}, rot[9] = {}, t[3] = {}, time = 0.0;
    const bool ok = parse_numbers(fields[0], 1, &ids[0]) && parse_numbers(fields[1], 1, &ids[1]) &&
                    parse_numbers(fields[2], 1, &ids[2]) && parse_numbers(fields[3], 1, &ids[3]) &&
                    parse_numbers(fields[4], 9, rot) && parse_numbers(fields[5], 3, t) &&
                    parse_numbers(fields[6], 1, &time);
    PF_CHECK(ok) << source << " line " << line_no
                 << ": malformed row (ids and score are numbers, R has 9 and t 3 space-separated numbers)";
    PF_CHECK(integer_id(ids[0], &r.scene_id) && integer_id(ids[1], &r.im_id) && integer_id(ids[2], &r.obj_id))
        << source << " line " << line_no << ": scene_id, im_id and obj_id must be integers";
    r.score = ids[3];
    for (int i = 0; i < 9; ++i) r.R(i / 3, i % 3) = rot[i];
    r.t_mm = Eigen::Vector3d(t[0], t[1], t[2]);
    r.time_s = time;
    results->push_back(r);
    return Status::Ok();
  };
  return read_csv_table(in, source, kBopResultsHeader, read_row);
}

Status read_bop_results_file(const std::string& path, std::vector<BopResult>* results) {
  std::ifstream in(path);
  PF_CHECK(in.good()) << "cannot open BOP results file '" << path << "'";
  return read_bop_results(in, "'" + path + "'", results);
}

}  // namespace pushflow::pose_metrics
