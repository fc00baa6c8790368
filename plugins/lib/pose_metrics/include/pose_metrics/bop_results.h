#pragma once
// BOP results files (https://bop.felk.cvut.cz/challenges/, "format of results"): one CSV row per estimate,
//
//   scene_id,im_id,obj_id,score,R,t,time
//   1,0,1,0.95,r11 r12 r13 r21 r22 r23 r31 r32 r33,t1 t2 t3,0.034
//
// R is the model-to-camera rotation row-major, t the translation in millimetres, time the image's processing time
// in seconds (-1 when unknown; BOP wants the same time on every row of one image).

#include <pushflow/status.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <fstream>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

namespace pushflow::pose_metrics {

struct BopResult {
  int scene_id = 0;
  int im_id = 0;
  int obj_id = 0;
  double score = 1.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // T_C_O rotation
  Eigen::Vector3d t_mm = Eigen::Vector3d::Zero();    // T_C_O translation, millimetres
  double time_s = -1.0;

  // From / to a camera-frame pose in metres.
  static BopResult from_pose(int scene_id, int im_id, int obj_id, double score, const Eigen::Isometry3d& T_C_O_m,
                             double time_s);
  Eigen::Isometry3d pose_m() const;
};

extern const char kBopResultsHeader[];  // "scene_id,im_id,obj_id,score,R,t,time"

// One row (no newline), full double precision.
std::string format_bop_result(const BopResult& r);

// Appends rows to a file, writing the header first. Rows are flushed so a stopped run keeps what it wrote.
class BopResultsWriter {
 public:
  Status open(const std::string& path);
  Status write(const BopResult& r);
  Status close();

 private:
  std::string path_;
  std::ofstream out_;
};

// Parses a results CSV; `source` names it in errors. The header line is required.
Status read_bop_results(std::istream& in, const std::string& source, std::vector<BopResult>* results);
Status read_bop_results_file(const std::string& path, std::vector<BopResult>* results);

}  // namespace pushflow::pose_metrics
