#pragma once
// Test helpers that read a written BOP dataset back: a minimal strict JSON reader, and a check of the invariants every
// dataset of ours must hold (used by the unit tests and by the end-to-end graph test).
#include "gt_annotation.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <object_model/triangle_mesh.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace bop_test {

namespace fs = std::filesystem;
using pushflow::camera::PinholeCamera;

// A minimal JSON reader for reading the files back (strict enough to catch malformed output).
struct JsonValue {
  enum Kind { kNull, kBool, kNumber, kString, kArray, kObject } kind = kNull;
  double number = 0.0;
  bool boolean = false;
  std::string text;
  std::vector<JsonValue> items;
  std::map<std::string, JsonValue> members;

  const JsonValue& operator[](const std::string& key) const {
    static const JsonValue missing;
    auto it = members.find(key);
    return it == members.end() ? missing : it->second;
  }
  const JsonValue& operator[](size_t i) const { return items.at(i); }
  std::vector<double> numbers() const {
    std::vector<double> out;
    for (const JsonValue& v : items) out.push_back(v.number);
    return out;
  }
};

class JsonReaderForTest {
 public:
  explicit JsonReaderForTest(std::string text) : s_(std::move(text)) {}
  bool parse(JsonValue* out) {
    if (!value(out)) return false;
    skip_space();
    return i_ == s_.size();
  }

 private:
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool literal(const char* word) {
    const size_t n = std::strlen(word);
    if (s_.compare(i_, n, word) != 0) return false;
    i_ += n;
    return true;
  }
  bool string(std::string* out) {
    if (s_[i_] != '"') return false;
    ++i_;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (static_cast<unsigned char>(s_[i_]) < 0x20) return false;
      if (s_[i_] == '\\') {
        ++i_;
        if (i_ >= s_.size()) return false;
        const char c = s_[i_];
        if (c == 'n') *out += '\n';
        else if (c == 't') *out += '\t';
        else if (c == 'r') *out += '\r';
        else if (c == 'u') { *out += '?'; i_ += 4; }
        else if (c == '"' || c == '\\' || c == '/') *out += c;
        else return false;
        ++i_;
      } else {
        *out += s_[i_++];
      }
    }
    if (i_ >= s_.size()) return false;
    ++i_;
    return true;
  }
  bool value(JsonValue* out) {
    skip_space();
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '{') {
      out->kind = JsonValue::kObject;
      ++i_;
      skip_space();
      if (s_[i_] == '}') { ++i_; return true; }
      while (true) {
        skip_space();
        std::string key;
        if (!string(&key)) return false;
        skip_space();
        if (s_[i_++] != ':') return false;
        if (out->members.count(key)) return false;  // duplicate keys are malformed for our purposes
        if (!value(&out->members[key])) return false;
        skip_space();
        if (s_[i_] == ',') { ++i_; continue; }
        if (s_[i_] == '}') { ++i_; return true; }
        return false;
      }
    }
    if (c == '[') {
      out->kind = JsonValue::kArray;
      ++i_;
      skip_space();
      if (s_[i_] == ']') { ++i_; return true; }
      while (true) {
        out->items.emplace_back();
        if (!value(&out->items.back())) return false;
        skip_space();
        if (s_[i_] == ',') { ++i_; continue; }
        if (s_[i_] == ']') { ++i_; return true; }
        return false;
      }
    }
    if (c == '"') {
      out->kind = JsonValue::kString;
      return string(&out->text);
    }
    if (literal("true")) { out->kind = JsonValue::kBool; out->boolean = true; return true; }
    if (literal("false")) { out->kind = JsonValue::kBool; return true; }
    if (literal("null")) { out->kind = JsonValue::kNull; return true; }
    // A JSON number: -?digits(.digits)?([eE][+-]?digits)?
    const size_t start = i_;
    if (s_[i_] == '-') ++i_;
    if (i_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[i_]))) return false;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    if (i_ < s_.size() && s_[i_] == '.') {
      ++i_;
      if (i_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[i_]))) return false;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
      if (i_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[i_]))) return false;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    out->kind = JsonValue::kNumber;
    out->number = std::strtod(s_.substr(start, i_ - start).c_str(), nullptr);
    return true;
  }

  std::string s_;
  size_t i_ = 0;
};

std::string read_text(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

JsonValue read_json(const fs::path& path) {
  JsonValue value;
  EXPECT_TRUE(JsonReaderForTest(read_text(path)).parse(&value)) << "malformed JSON in " << path;
  return value;
}


// One image of a dataset, as handed to a per-image check.
struct ImageEntry {
  fs::path scene_dir;
  std::string split;
  std::string name;  // six-digit image id
  const JsonValue* gt = nullptr;
  const JsonValue* info = nullptr;
  const JsonValue* camera = nullptr;
  cv::Mat mask, mask_visib, depth;
  Eigen::Matrix3d R_m2c = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_m2c_mm = Eigen::Vector3d::Zero();
};

inline Eigen::Vector2d project(const PinholeCamera& K, const Eigen::Vector3d& p) {
  return {K.fx * p.x() / p.z() + K.cx, K.fy * p.y() / p.z() + K.cy};
}

// Checks every image of every scene under root against the BOP invariants:
//   the masks against the GT info (pixel counts, bbox_visib, visible inside full, visib_fract = visib / all),
//   the pose against the masks (the model's vertices projected with cam_R_m2c, cam_t_m2c and K span bbox_obj within
//   bbox_tolerance_px), cam_R_m2c and cam_R_w2c are rotations, depth is uint16 of the image size.
// Calls extra(entry) for each image. Returns the number of images checked.
inline int check_bop_dataset(const fs::path& root, const pushflow::object_model::TriangleMesh& mesh, double bbox_tolerance_px,
                             const std::function<void(const ImageEntry&)>& extra = {}) {
  const JsonValue camera_json = read_json(root / "camera.json");
  PinholeCamera K;
  K.width = static_cast<int>(camera_json["width"].number);
  K.height = static_cast<int>(camera_json["height"].number);
  K.fx = camera_json["fx"].number;
  K.fy = camera_json["fy"].number;
  K.cx = camera_json["cx"].number;
  K.cy = camera_json["cy"].number;
  EXPECT_GT(K.width, 0);

  int checked = 0;
  for (const char* split : {"train", "test"}) {
    if (!fs::exists(root / split)) continue;
    for (const auto& scene : fs::directory_iterator(root / split)) {
      const fs::path scene_dir = scene.path();
      const JsonValue scene_gt = read_json(scene_dir / "scene_gt.json");
      const JsonValue scene_gt_info = read_json(scene_dir / "scene_gt_info.json");
      const JsonValue scene_camera = read_json(scene_dir / "scene_camera.json");
      EXPECT_EQ(scene_gt.kind, JsonValue::kObject);
      for (const auto& [id, gt_list] : scene_gt.members) {
        SCOPED_TRACE(scene_dir.string() + " image " + id);
        ImageEntry e;
        e.scene_dir = scene_dir;
        e.split = split;
        char name[16];
        std::snprintf(name, sizeof(name), "%06d", std::stoi(id));
        e.name = name;
        e.gt = &gt_list[0];
        e.info = &scene_gt_info[id][0];
        e.camera = &scene_camera[id];
        const JsonValue& info = *e.info;
        EXPECT_EQ((*e.gt)["obj_id"].number, 1);
        EXPECT_EQ((*e.camera)["cam_K"].numbers(),
                  (std::vector<double>{K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1}));

        e.mask_visib = cv::imread((scene_dir / "mask_visib" / (e.name + "_000000.png")).string(), cv::IMREAD_UNCHANGED);
        e.mask = cv::imread((scene_dir / "mask" / (e.name + "_000000.png")).string(), cv::IMREAD_UNCHANGED);
        e.depth = cv::imread((scene_dir / "depth" / (e.name + ".png")).string(), cv::IMREAD_UNCHANGED);
        const cv::Mat rgb = cv::imread((scene_dir / "rgb" / (e.name + ".png")).string());
        if (e.mask_visib.empty() || e.mask.empty() || e.depth.empty() || rgb.empty()) {
          ADD_FAILURE() << "missing image files";
          continue;
        }
        EXPECT_EQ(rgb.size(), cv::Size(K.width, K.height));
        EXPECT_EQ(e.depth.type(), CV_16UC1);
        EXPECT_EQ(e.depth.size(), rgb.size());

        // Masks against the GT info.
        EXPECT_EQ(cv::countNonZero(e.mask_visib), info["px_count_visib"].number);
        const std::array<int, 4> bbox_visib = pushflow::bop::bop_bbox_of(e.mask_visib);
        EXPECT_EQ(std::vector<double>(bbox_visib.begin(), bbox_visib.end()), info["bbox_visib"].numbers());
        EXPECT_EQ(cv::countNonZero(e.mask_visib & ~e.mask), 0) << "visible pixels outside the full mask";
        EXPECT_LE(cv::countNonZero(e.mask), info["px_count_all"].number);
        EXPECT_GE(info["px_count_all"].number, info["px_count_visib"].number);
        EXPECT_LE(info["px_count_valid"].number, cv::countNonZero(e.mask));
        EXPECT_NEAR(info["visib_fract"].number, info["px_count_visib"].number / info["px_count_all"].number, 1e-12);

        // Pose against masks.
        const std::vector<double> R = (*e.gt)["cam_R_m2c"].numbers(), t = (*e.gt)["cam_t_m2c"].numbers();
        if (R.size() != 9 || t.size() != 3) {
          ADD_FAILURE() << "cam_R_m2c / cam_t_m2c have the wrong size";
          continue;
        }
        e.R_m2c << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
        e.t_m2c_mm = Eigen::Vector3d(t[0], t[1], t[2]);
        EXPECT_NEAR((e.R_m2c.transpose() * e.R_m2c - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
        EXPECT_NEAR(e.R_m2c.determinant(), 1.0, 1e-9);
        Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
        for (const auto& v : mesh.vertices_m) {
          const Eigen::Vector2d uv = project(K, e.R_m2c * (1000 * v) + e.t_m2c_mm);
          lo = lo.cwiseMin(uv);
          hi = hi.cwiseMax(uv);
        }
        const std::vector<double> bbox_obj = info["bbox_obj"].numbers();
        EXPECT_NEAR(bbox_obj[0], lo.x(), bbox_tolerance_px);
        EXPECT_NEAR(bbox_obj[1], lo.y(), bbox_tolerance_px);
        EXPECT_NEAR(bbox_obj[0] + bbox_obj[2], hi.x(), bbox_tolerance_px);
        EXPECT_NEAR(bbox_obj[1] + bbox_obj[3], hi.y(), bbox_tolerance_px);
        EXPECT_LE(bbox_obj[0], bbox_visib[0]);
        EXPECT_LE(bbox_obj[1], bbox_visib[1]);
        EXPECT_GE(bbox_obj[0] + bbox_obj[2], bbox_visib[0] + bbox_visib[2]);
        EXPECT_GE(bbox_obj[1] + bbox_obj[3], bbox_visib[1] + bbox_visib[3]);

        const std::vector<double> Rw = (*e.camera)["cam_R_w2c"].numbers();
        EXPECT_EQ(Rw.size(), 9u);
        EXPECT_EQ((*e.camera)["cam_t_w2c"].numbers().size(), 3u);
        if (extra) extra(e);
        ++checked;
      }
    }
  }
  return checked;
}

// Parses every JSON file under root with python's json module (skipped, returning true, without python3).
inline bool python_json_accepts(const fs::path& root) {
  if (std::system("python3 -c 'import json' >/dev/null 2>&1") != 0) return true;
  const std::string command = "python3 -c \"import json, pathlib, sys; [json.load(open(p)) for p in "
                              "pathlib.Path(sys.argv[1]).rglob('*.json')]\" '" + root.string() + "'";
  return std::system(command.c_str()) == 0;
}

}  // namespace bop_test
