#include "pose_metrics/ply_model.h"

#include <fstream>
#include <sstream>

namespace pushflow::metrics {
namespace {

struct Element {
  std::string name;
  long count = 0;
  std::vector<std::string> properties;  // scalar property names; "list" properties are recorded as "list:<name>"
};

}  // namespace

Status read_ply(const std::string& path, PlyModel* model) {
  std::ifstream in(path);
  PF_CHECK(in.good()) << "cannot open PLY file '" << path << "'";
  std::string line;
  int line_no = 0;
  auto where = [&]() { return "'" + path + "' line " + std::to_string(line_no); };

  std::getline(in, line);
  ++line_no;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  PF_CHECK(line == "ply") << where() << ": not a PLY file (first line is '" << line << "')";

  std::vector<Element> elements;
  bool header_done = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string keyword;
    ls >> keyword;
    if (keyword == "format") {
      std::string format;
      ls >> format;
      PF_CHECK(format == "ascii") << where() << ": only ASCII PLY is supported (format is '" << format << "')";
    } else if (keyword == "element") {
      Element e;
      ls >> e.name >> e.count;
      PF_CHECK(!ls.fail() && e.count >= 0) << where() << ": malformed element line '" << line << "'";
      elements.push_back(e);
    } else if (keyword == "property") {
      PF_CHECK(!elements.empty()) << where() << ": property before any element";
      std::string type, name;
      ls >> type;
      if (type == "list") {
        std::string count_type, item_type;
        ls >> count_type >> item_type >> name;
        elements.back().properties.push_back("list:" + name);
      } else {
        ls >> name;
        elements.back().properties.push_back(name);
      }
    } else if (keyword == "end_header") {
      header_done = true;
      break;
    }
    // comment, obj_info: ignored
  }
  PF_CHECK(header_done) << "'" << path << "': no end_header";

  model->vertices.clear();
  model->triangles.clear();
  for (const Element& e : elements) {
    int ix = -1, iy = -1, iz = -1;
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      if (e.properties[k] == "x") ix = k;
      if (e.properties[k] == "y") iy = k;
      if (e.properties[k] == "z") iz = k;
    }
    if (e.name == "vertex") {
      PF_CHECK(ix >= 0 && iy >= 0 && iz >= 0) << "'" << path << "': vertex element without x, y, z properties";
      for (const std::string& p : e.properties) {
        PF_CHECK(p.rfind("list:", 0) != 0) << "'" << path << "': list properties on vertices are not supported";
      }
      model->vertices.reserve(e.count);
    }
    for (long i = 0; i < e.count; ++i) {
      PF_CHECK(std::getline(in, line)) << "'" << path << "': ends inside element '" << e.name << "' (" << i << " of "
                                       << e.count << " rows)";
      ++line_no;
      std::istringstream ls(line);
      if (e.name == "vertex") {
        std::vector<double> values(e.properties.size());
        for (double& v : values) ls >> v;
        PF_CHECK(!ls.fail()) << where() << ": expected " << values.size() << " numbers in a vertex row";
        model->vertices.emplace_back(values[ix], values[iy], values[iz]);
      } else if (e.name == "face") {
        PF_CHECK(e.properties.size() == 1 && e.properties[0].rfind("list:", 0) == 0)
            << "'" << path << "': face element must have exactly one list property";
        int n = 0;
        ls >> n;
        std::vector<int> idx(n > 0 ? n : 0);
        for (int& v : idx) ls >> v;
        PF_CHECK(!ls.fail() && n >= 3) << where() << ": malformed face row";
        for (int v : idx) {
          PF_CHECK(v >= 0 && v < static_cast<int>(model->vertices.size()))
              << where() << ": face refers to vertex " << v << " of " << model->vertices.size();
        }
        for (int k = 1; k + 1 < n; ++k) model->triangles.push_back({idx[0], idx[k], idx[k + 1]});
      }
      // other elements: skipped row by row
    }
  }
  PF_CHECK(!model->vertices.empty()) << "'" << path << "': no vertices";
  return Status::Ok();
}

Status write_ply(const std::string& path, const PlyModel& model) {
  std::ofstream out(path);
  PF_CHECK(out.good()) << "cannot write PLY file '" << path << "'";
  out << "ply\nformat ascii 1.0\nelement vertex " << model.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << model.triangles.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  out.precision(9);
  for (const Eigen::Vector3d& v : model.vertices) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : model.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  PF_CHECK(out.good()) << "error while writing '" << path << "'";
  return Status::Ok();
}

}  // namespace pushflow::metrics
