#pragma once
// Image boxes per frame, for mIoU: the estimated boxes (e.g. the RoI boxes of a run) as CSV,
//
//   scene_id,im_id,obj_id,x0,y0,x1,y1          (pixels, top-left and bottom-right corners)
//
// and the ground-truth boxes of a BOP scene_gt_info.json ("bbox_obj" or "bbox_visib", [x, y, width, height]; its
// i-th entry of an image belongs to the i-th entry of scene_gt.json, which names the object).

#include "pose_metrics/box_iou.h"

#include <pushflow/status.h>

#include <istream>
#include <string>
#include <vector>

namespace pushflow::pose_metrics {

struct BoxRecord {
  int scene_id = 0;
  int im_id = 0;
  int obj_id = 0;
  Box2d box;
};

extern const char kBoxRecordsHeader[];  // "scene_id,im_id,obj_id,x0,y0,x1,y1"

std::string format_box_record(const BoxRecord& r);
Status read_box_records(std::istream& in, const std::string& source, std::vector<BoxRecord>* records);
Status read_box_records_file(const std::string& path, std::vector<BoxRecord>* records);

// Ground-truth boxes of one scene; obj_id comes from scene_gt.json (same image key, same position).
// `field` is "bbox_obj" (the whole object's projection) or "bbox_visib" (its visible part).
Status read_scene_gt_boxes(const std::string& scene_gt_path, const std::string& scene_gt_info_path,
                           const std::string& field, int scene_id, std::vector<BoxRecord>* boxes);

// The mean IoU over ground-truth boxes of obj_id that have an estimated box of the same image and object (the
// first one); `matched` receives how many had one.
double mean_iou_of_records(const std::vector<BoxRecord>& estimates, const std::vector<BoxRecord>& ground_truth,
                           int scene_id, int obj_id, int* matched);

}  // namespace pushflow::pose_metrics
