#include <sim/box_model.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pushflow::sim {
namespace {

int px(double metres, double px_per_m) { return static_cast<int>(std::lround(metres * px_per_m)); }

// One face: outward normal, the directions that are "right" and "up" on its texture rectangle, and its half sizes
// along them.
struct FaceFrame {
  Eigen::Vector3d normal, right, up;
  double half_right, half_up;
};

std::array<FaceFrame, 6> face_frames(const Eigen::Vector3d& size_m) {
  const Eigen::Vector3d h = size_m / 2;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  // Order -y, +x, +y, -x, +z, -z, as in BoxTextureLayout::face_rects.
  return {{{-Y, X, Z, h.x(), h.z()},
           {X, Y, Z, h.y(), h.z()},
           {Y, -X, Z, h.x(), h.z()},
           {-X, -Y, Z, h.y(), h.z()},
           {Z, X, Y, h.x(), h.y()},
           {-Z, X, -Y, h.x(), h.y()}}};
}

}  // namespace

Eigen::Vector3d BoxMesh::extent_m() const {
  if (positions_m.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = positions_m[0], hi = positions_m[0];
  for (const auto& p : positions_m) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return hi - lo;
}

BoxTextureLayout make_box_texture_layout(const Eigen::Vector3d& size_m, double px_per_m) {
  const int pad = kBoxTexturePadPx;
  const int sx = px(size_m.x(), px_per_m), sy = px(size_m.y(), px_per_m), sz = px(size_m.z(), px_per_m);
  BoxTextureLayout layout;
  int x = pad;
  const int side_widths[4] = {sx, sy, sx, sy};  // -y, +x, +y, -x
  for (int i = 0; i < 4; ++i) {
    layout.face_rects[i] = cv::Rect(x, pad, side_widths[i], sz);
    x += side_widths[i] + pad;
  }
  layout.face_rects[4] = cv::Rect(pad, 2 * pad + sz, sx, sy);           // +z
  layout.face_rects[5] = cv::Rect(2 * pad + sx, 2 * pad + sz, sx, sy);  // -z
  layout.width_px = x;
  layout.height_px = 3 * pad + sz + sy;
  return layout;
}

BoxMesh make_box_mesh(const Eigen::Vector3d& size_m, const BoxTextureLayout& layout) {
  BoxMesh mesh;
  const auto faces = face_frames(size_m);
  const double w = layout.width_px, h = layout.height_px;
  for (int f = 0; f < 6; ++f) {
    const FaceFrame& ff = faces[f];
    const cv::Rect& r = layout.face_rects[f];
    const Eigen::Vector3d centre = ff.normal.cwiseProduct(size_m / 2);
    const int base = static_cast<int>(mesh.positions_m.size());
    // Corners: bottom-left, bottom-right, top-right, top-left of the face as seen from outside.
    const double sr[4] = {-1, 1, 1, -1}, su[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
      mesh.positions_m.push_back(centre + sr[k] * ff.half_right * ff.right + su[k] * ff.half_up * ff.up);
      mesh.normals.push_back(ff.normal);
      const double col = sr[k] < 0 ? r.x : r.x + r.width;
      const double row = su[k] < 0 ? r.y + r.height : r.y;  // image rows grow downwards
      mesh.uv.emplace_back(col / w, 1.0 - row / h);
    }
    mesh.triangles.push_back({base, base + 1, base + 2});
    mesh.triangles.push_back({base, base + 2, base + 3});
  }
  return mesh;
}

Status write_box_ply(const BoxMesh& mesh, const std::string& path, const std::string& texture_file_name) {
  std::ofstream out(path);
  PF_CHECK(out.good()) << "cannot write the box model '" << path << "'";
  out << "ply\nformat ascii 1.0\n"
      << "comment box model in millimetres, object frame at the box centre (x along the longest side, z up)\n"
      << "comment TextureFile " << texture_file_name << "\n"
      << "element vertex " << mesh.positions_m.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property float nx\nproperty float ny\nproperty float nz\n"
      << "property float texture_u\nproperty float texture_v\n"
      << "element face " << mesh.triangles.size() << "\n"
      << "property list uchar int vertex_indices\nend_header\n";
  char line[256];
  for (size_t i = 0; i < mesh.positions_m.size(); ++i) {
    const Eigen::Vector3d p = mesh.positions_m[i] * 1000.0;
    const Eigen::Vector3d n = mesh.normals[i] + Eigen::Vector3d::Zero();  // + 0 turns -0 into 0
    std::snprintf(line, sizeof(line), "%.4f %.4f %.4f %.6f %.6f %.6f %.6f %.6f\n", p.x(), p.y(), p.z(), n.x(), n.y(),
                  n.z(), mesh.uv[i].x(), mesh.uv[i].y());
    out << line;
  }
  for (const auto& t : mesh.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  PF_CHECK(out.good()) << "writing the box model '" << path << "' failed";
  return Status::Ok();
}

Status read_box_ply(const std::string& path, BoxMesh* mesh) {
  std::error_code no_status;
  PF_CHECK(!std::filesystem::is_directory(path, no_status))
      << "object model file '" << path << "': is a folder, not a file";
  std::ifstream in(path);
  PF_CHECK(in.good()) << "object model file '" << path << "' not found or unreadable";
  std::string line;
  std::getline(in, line);
  PF_CHECK(line.rfind("ply", 0) == 0) << "'" << path << "' is not a PLY file";
  size_t vertex_count = 0, face_count = 0;
  std::vector<std::string> vertex_props;
  std::string element;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      std::string fmt;
      ls >> fmt;
      PF_CHECK(fmt == "ascii") << "'" << path << "': only ASCII PLY is supported, found '" << fmt << "'";
    } else if (word == "element") {
      size_t count = 0;
      ls >> element >> count;
      if (element == "vertex") vertex_count = count;
      if (element == "face") face_count = count;
    } else if (word == "property" && element == "vertex") {
      std::string type, name;
      ls >> type >> name;
      vertex_props.push_back(name);
    } else if (word == "end_header") {
      break;
    }
  }
  auto index_of = [&](const std::string& name) {
    for (size_t i = 0; i < vertex_props.size(); ++i)
      if (vertex_props[i] == name) return static_cast<int>(i);
    return -1;
  };
  const int ix = index_of("x"), iy = index_of("y"), iz = index_of("z");
  const int inx = index_of("nx"), iny = index_of("ny"), inz = index_of("nz");
  int iu = index_of("texture_u"), iv = index_of("texture_v");
  if (iu < 0) iu = index_of("s"), iv = index_of("t");
  PF_CHECK(ix >= 0 && iy >= 0 && iz >= 0) << "'" << path << "': vertices lack x, y, z";
  PF_CHECK(inx >= 0 && iny >= 0 && inz >= 0) << "'" << path << "': vertices lack normals nx, ny, nz";
  PF_CHECK(iu >= 0 && iv >= 0) << "'" << path << "': vertices lack texture coordinates (texture_u, texture_v)";
  *mesh = BoxMesh();
  std::vector<double> values(vertex_props.size());
  for (size_t i = 0; i < vertex_count; ++i) {
    for (double& v : values) in >> v;
    PF_CHECK(!in.fail()) << "'" << path << "': vertex " << i << " is malformed";
    mesh->positions_m.emplace_back(values[ix] / 1000.0, values[iy] / 1000.0, values[iz] / 1000.0);
    mesh->normals.emplace_back(values[inx], values[iny], values[inz]);
    mesh->uv.emplace_back(values[iu], values[iv]);
  }
  for (size_t i = 0; i < face_count; ++i) {
    int n = 0;
    std::array<int, 3> t{};
    in >> n >> t[0] >> t[1] >> t[2];
    PF_CHECK(!in.fail() && n == 3) << "'" << path << "': face " << i << " is not a triangle";
    for (int k : t)
      PF_CHECK(k >= 0 && static_cast<size_t>(k) < vertex_count) << "'" << path << "': face " << i
                                                                  << " refers to a missing vertex " << k;
    mesh->triangles.push_back(t);
  }
  PF_CHECK(vertex_count > 0 && face_count > 0) << "'" << path << "' holds no mesh";
  return Status::Ok();
}

}  // namespace pushflow::sim
