#pragma once
// The box's surface model: 24 vertices (4 per face, so each face has its own normal and texture coordinates) and
// 12 triangles, in the object frame O (origin at the box centre). The same model is written to the shipped
// obj_000001.ply (millimetres) and read back by the world to draw the box, so renderer and vision agree on it.
//
// Texture layout (an atlas drawn by box_texture.h, origin at the image's top-left, px_per_m pixels per metre):
//   row 1: the four side faces as one strip, unfolded around the box: -y, +x, +y, -x (image up = +z)
//   row 2: top (+z, image right = +x, image up = +y) and bottom (-z, image right = +x, image up = -y)
// Texture coordinates follow the PLY/OpenGL habit: u to the right, v = 0 at the image's bottom row.

#include <pushflow/status.h>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <array>
#include <string>
#include <vector>

namespace pushflow::sim {

struct BoxMesh {
  std::vector<Eigen::Vector3d> positions_m;  // object frame, metres
  std::vector<Eigen::Vector3d> normals;      // unit, outward
  std::vector<Eigen::Vector2d> uv;           // texture coordinates in [0, 1]
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside

  // Extent along x, y, z of the vertices (the box size for a box mesh).
  Eigen::Vector3d extent_m() const;
};

// Where each face sits in the texture atlas.
struct BoxTextureLayout {
  int width_px = 0;
  int height_px = 0;
  // Pixel rectangles of the faces, in the order -y, +x, +y, -x, +z, -z.
  std::array<cv::Rect, 6> face_rects;
};

inline constexpr double kBoxTexturePxPerM = 500.0;
inline constexpr int kBoxTexturePadPx = 4;

BoxTextureLayout make_box_texture_layout(const Eigen::Vector3d& size_m, double px_per_m = kBoxTexturePxPerM);

// The 24-vertex box with texture coordinates matching make_box_texture_layout(size_m).
BoxMesh make_box_mesh(const Eigen::Vector3d& size_m, const BoxTextureLayout& layout);

// ASCII PLY with x y z (millimetres), nx ny nz, texture_u texture_v, and triangle faces.
Status write_box_ply(const BoxMesh& mesh, const std::string& path, const std::string& texture_file_name);
// Reads a PLY written by write_box_ply (or any ASCII PLY with those vertex properties); positions come back in metres.
Status read_box_ply(const std::string& path, BoxMesh* mesh);

}  // namespace pushflow::sim
