// PLY reading: the header is parsed into a list of elements and their properties, then the body is read value by
// value (as text or as little-endian binary) into doubles, keeping only vertex positions and face index lists.

#include "object_model/triangle_mesh.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace pushflow::object_model {
namespace {

using pushflow::Status;
using pushflow::StatusBuilder;

enum class ScalarType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64, kUnknown };

ScalarType parse_scalar_type(const std::string& name) {
  if (name == "char" || name == "int8") return ScalarType::kInt8;
  if (name == "uchar" || name == "uint8") return ScalarType::kUint8;
  if (name == "short" || name == "int16") return ScalarType::kInt16;
  if (name == "ushort" || name == "uint16") return ScalarType::kUint16;
  if (name == "int" || name == "int32") return ScalarType::kInt32;
  if (name == "uint" || name == "uint32") return ScalarType::kUint32;
  if (name == "float" || name == "float32") return ScalarType::kFloat32;
  if (name == "double" || name == "float64") return ScalarType::kFloat64;
  return ScalarType::kUnknown;
}

struct Property {
  std::string name;
  bool is_list = false;
  ScalarType count_type = ScalarType::kUint8;  // lists only
  ScalarType value_type = ScalarType::kFloat32;
};

struct Element {
  std::string name;
  int64_t count = 0;
  std::vector<Property> properties;
};

enum class Encoding { kAscii, kBinaryLittleEndian };

// Reads one scalar of the given type from the body, as text or as little-endian bytes.
class BodyReader {
 public:
  BodyReader(std::istream& in, Encoding encoding) : in_(in), encoding_(encoding) {}

  bool read(ScalarType type, double* value) {
    if (encoding_ == Encoding::kAscii) return static_cast<bool>(in_ >> *value);
    switch (type) {
      case ScalarType::kInt8: return read_binary<int8_t>(value);
      case ScalarType::kUint8: return read_binary<uint8_t>(value);
      case ScalarType::kInt16: return read_binary<int16_t>(value);
      case ScalarType::kUint16: return read_binary<uint16_t>(value);
      case ScalarType::kInt32: return read_binary<int32_t>(value);
      case ScalarType::kUint32: return read_binary<uint32_t>(value);
      case ScalarType::kFloat32: return read_binary<float>(value);
      case ScalarType::kFloat64: return read_binary<double>(value);
      case ScalarType::kUnknown: return false;
    }
    return false;
  }

 private:
  // The host is little-endian (x86-64 and aarch64 Linux), so the bytes copy straight into the value.
  template <class T>
  bool read_binary(double* value) {
    T v;
    char bytes[sizeof(T)];
    if (!in_.read(bytes, sizeof(T))) return false;
    std::memcpy(&v, bytes, sizeof(T));
    *value = static_cast<double>(v);
    return true;
  }

  std::istream& in_;
  Encoding encoding_;
};

Status parse_header(std::istream& in, const std::string& path, Encoding* encoding, std::vector<Element>* elements) {
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) {
    return StatusBuilder() << "PLY file '" << path << "': does not start with 'ply'";
  }
  bool have_format = false;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") {
      PF_CHECK(have_format) << "PLY file '" << path << "': no 'format' line in the header";
      return Status::Ok();
    }
    if (keyword == "comment" || keyword == "obj_info" || keyword.empty()) continue;
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format == "ascii") {
        *encoding = Encoding::kAscii;
      } else if (format == "binary_little_endian") {
        *encoding = Encoding::kBinaryLittleEndian;
      } else {
        return StatusBuilder() << "PLY file '" << path << "': format '" << format
                               << "' is not supported (ascii and binary_little_endian are)";
      }
      have_format = true;
    } else if (keyword == "element") {
      Element e;
      PF_CHECK(words >> e.name >> e.count && e.count >= 0)
          << "PLY file '" << path << "' line " << line_number << ": malformed element line '" << line << "'";
      elements->push_back(e);
    } else if (keyword == "property") {
      PF_CHECK(!elements->empty()) << "PLY file '" << path << "' line " << line_number
                                   << ": property before any element";
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, value_type;
        words >> count_type >> value_type >> p.name;
        p.is_list = true;
        p.count_type = parse_scalar_type(count_type);
        p.value_type = parse_scalar_type(value_type);
      } else {
        words >> p.name;
        p.value_type = parse_scalar_type(type);
      }
      PF_CHECK(!p.name.empty() && p.value_type != ScalarType::kUnknown && p.count_type != ScalarType::kUnknown)
          << "PLY file '" << path << "' line " << line_number << ": malformed property line '" << line << "'";
      elements->back().properties.push_back(p);
    } else {
      return StatusBuilder() << "PLY file '" << path << "' line " << line_number << ": unknown header keyword '"
                             << keyword << "'";
    }
  }
  return StatusBuilder() << "PLY file '" << path << "': header has no 'end_header'";
}

int find_property(const Element& e, const std::string& name) {
  for (size_t i = 0; i < e.properties.size(); ++i) {
    if (e.properties[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

Status read_ply_mesh(const std::string& path, double metres_per_unit, TriangleMesh* mesh) {
  PF_CHECK(metres_per_unit > 0) << "PLY file '" << path << "': metres_per_unit must be positive, got "
                                << metres_per_unit;
  std::error_code no_status;
  PF_CHECK(!std::filesystem::is_directory(path, no_status)) << "PLY file '" << path << "': is a folder, not a file";
  std::ifstream in(path, std::ios::binary);
  PF_CHECK(in.good()) << "PLY file '" << path << "': cannot open it";

  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  PF_RETURN_IF_ERROR(parse_header(in, path, &encoding, &elements));

  TriangleMesh result;
  BodyReader reader(in, encoding);
  std::vector<double> values;
  std::vector<double> list;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    const int ix = find_property(e, "x"), iy = find_property(e, "y"), iz = find_property(e, "z");
    int iface = find_property(e, "vertex_indices");
    if (iface < 0) iface = find_property(e, "vertex_index");
    PF_CHECK(!is_vertex || (ix >= 0 && iy >= 0 && iz >= 0))
        << "PLY file '" << path << "': vertex element lacks x, y or z";
    PF_CHECK(!is_face || (iface >= 0 && e.properties[iface].is_list))
        << "PLY file '" << path << "': face element lacks a vertex_indices list";

    // An element without properties has nothing in the body, however large its count: skip it rather than count
    // to 2^63 reading nothing.
    if (e.properties.empty()) continue;
    values.assign(e.properties.size(), 0.0);
    for (int64_t n = 0; n < e.count; ++n) {
      for (size_t p = 0; p < e.properties.size(); ++p) {
        const Property& prop = e.properties[p];
        if (!prop.is_list) {
          PF_CHECK(reader.read(prop.value_type, &values[p]))
              << "PLY file '" << path << "': body ends early in element '" << e.name << "' #" << n;
          continue;
        }
        double count = 0;
        PF_CHECK(reader.read(prop.count_type, &count) && count >= 0 && count < 1e6)
            << "PLY file '" << path << "': bad list length in element '" << e.name << "' #" << n;
        list.resize(static_cast<size_t>(count));
        for (double& item : list) {
          PF_CHECK(reader.read(prop.value_type, &item))
              << "PLY file '" << path << "': body ends early in element '" << e.name << "' #" << n;
        }
        if (is_face && static_cast<int>(p) == iface) {
          PF_CHECK(list.size() >= 3) << "PLY file '" << path << "': face #" << n << " has fewer than 3 vertices";
          for (double index : list) {  // checked before the cast to int, which is undefined outside int's range
            PF_CHECK(index >= 0 && index <= std::numeric_limits<int>::max())
                << "PLY file '" << path << "': face #" << n << " has vertex index " << index
                << ", not an index";
          }
          for (size_t k = 1; k + 1 < list.size(); ++k) {  // fan triangulation of a convex polygon
            result.triangles.push_back(
                {static_cast<int>(list[0]), static_cast<int>(list[k]), static_cast<int>(list[k + 1])});
          }
        }
      }
      if (is_vertex) {
        result.vertices_m.emplace_back(values[ix] * metres_per_unit, values[iy] * metres_per_unit,
                                       values[iz] * metres_per_unit);
      }
    }
  }

  PF_CHECK(!result.vertices_m.empty()) << "PLY file '" << path << "': no vertices";
  PF_CHECK(!result.triangles.empty()) << "PLY file '" << path << "': no faces (a mesh with triangles is needed)";
  const int num_vertices = static_cast<int>(result.vertices_m.size());
  for (size_t t = 0; t < result.triangles.size(); ++t) {
    for (int index : result.triangles[t]) {
      PF_CHECK(index >= 0 && index < num_vertices) << "PLY file '" << path << "': face index " << index
                                                   << " out of range (" << num_vertices << " vertices)";
    }
  }
  *mesh = std::move(result);
  return Status::Ok();
}

}  // namespace pushflow::object_model
