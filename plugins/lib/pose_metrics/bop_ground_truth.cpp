#include "pose_metrics/bop_ground_truth.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace pushflow::metrics {
namespace {

using google::protobuf::Struct;
using google::protobuf::Value;

// Any JSON object parses into google.protobuf.Struct, which saves a JSON library.
Status read_json_object(const std::string& path, Struct* object) {
  std::ifstream in(path);
  PF_CHECK(in.good()) << "cannot open '" << path << "'";
  std::stringstream text;
  text << in.rdbuf();
  const auto status = google::protobuf::util::JsonStringToMessage(text.str(), object);
  PF_CHECK(status.ok()) << "'" << path << "' is not a JSON object: " << status.ToString();
  return Status::Ok();
}

bool parse_int_key(const std::string& key, int* value) {
  char* end = nullptr;
  const long v = std::strtol(key.c_str(), &end, 10);
  if (key.empty() || *end != '\0') return false;
  *value = static_cast<int>(v);
  return true;
}

Status read_numbers(const Struct& entry, const std::string& field, int count, const std::string& where,
                    double* out) {
  auto it = entry.fields().find(field);
  PF_CHECK(it != entry.fields().end() && it->second.has_list_value()) << where << ": no list '" << field << "'";
  const auto& list = it->second.list_value();
  PF_CHECK(list.values_size() == count) << where << ": '" << field << "' has " << list.values_size()
                                        << " values, expected " << count;
  for (int i = 0; i < count; ++i) {
    PF_CHECK(list.values(i).kind_case() == Value::kNumberValue) << where << ": '" << field << "' holds a non-number";
    out[i] = list.values(i).number_value();
  }
  return Status::Ok();
}

}  // namespace

Status read_scene_gt(const std::string& path, std::vector<GtPose>* poses) {
  Struct root;
  PF_RETURN_IF_ERROR(read_json_object(path, &root));
  poses->clear();
  for (const auto& [key, value] : root.fields()) {
    GtPose base;
    PF_CHECK(parse_int_key(key, &base.im_id)) << "'" << path << "': key '" << key << "' is not an image id";
    PF_CHECK(value.has_list_value()) << "'" << path << "' image " << key << ": expected a list of objects";
    int k = 0;
    for (const Value& item : value.list_value().values()) {
      const std::string where = "'" + path + "' image " + key + " entry " + std::to_string(k++);
      PF_CHECK(item.has_struct_value()) << where << ": expected an object";
      const Struct& entry = item.struct_value();
      GtPose pose = base;
      double rot[9] = {}, t[3] = {}, obj_id = 0.0;
      PF_RETURN_IF_ERROR(read_numbers(entry, "cam_R_m2c", 9, where, rot));
      PF_RETURN_IF_ERROR(read_numbers(entry, "cam_t_m2c", 3, where, t));
      auto id = entry.fields().find("obj_id");
      PF_CHECK(id != entry.fields().end() && id->second.kind_case() == Value::kNumberValue)
          << where << ": no numeric 'obj_id'";
      obj_id = id->second.number_value();
      for (int i = 0; i < 9; ++i) pose.R(i / 3, i % 3) = rot[i];
      pose.t_mm = Eigen::Vector3d(t[0], t[1], t[2]);
      pose.obj_id = static_cast<int>(obj_id);
      poses->push_back(pose);
    }
  }
  std::stable_sort(poses->begin(), poses->end(), [](const GtPose& a, const GtPose& b) { return a.im_id < b.im_id; });
  return Status::Ok();
}

Status read_models_info_diameters(const std::string& path, std::map<int, double>* diameters_mm) {
  Struct root;
  PF_RETURN_IF_ERROR(read_json_object(path, &root));
  diameters_mm->clear();
  for (const auto& [key, value] : root.fields()) {
    int obj_id = 0;
    PF_CHECK(parse_int_key(key, &obj_id)) << "'" << path << "': key '" << key << "' is not an object id";
    PF_CHECK(value.has_struct_value()) << "'" << path << "' object " << key << ": expected an object";
    auto it = value.struct_value().fields().find("diameter");
    PF_CHECK(it != value.struct_value().fields().end() && it->second.kind_case() == Value::kNumberValue &&
             it->second.number_value() > 0.0)
        << "'" << path << "' object " << key << ": no positive 'diameter'";
    (*diameters_mm)[obj_id] = it->second.number_value();
  }
  return Status::Ok();
}

}  // namespace pushflow::metrics
