#include "ply_reader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mesh_text.h"
#include "pathwarp/planner/format_number.h"

namespace pathwarp {
namespace {

enum class Encoding { kAscii, kLittleEndian, kBigEndian };

struct ScalarType {
  const char* name;
  int bytes;
  bool integer;
  double min, max;  // range of the integer types
};

constexpr ScalarType kTypes[] = {
    {"char", 1, true, -128, 127},
    {"int8", 1, true, -128, 127},
    {"uchar", 1, true, 0, 255},
    {"uint8", 1, true, 0, 255},
    {"short", 2, true, -32768, 32767},
    {"int16", 2, true, -32768, 32767},
    {"ushort", 2, true, 0, 65535},
    {"uint16", 2, true, 0, 65535},
    {"int", 4, true, -2147483648.0, 2147483647.0},
    {"int32", 4, true, -2147483648.0, 2147483647.0},
    {"uint", 4, true, 0, 4294967295.0},
    {"uint32", 4, true, 0, 4294967295.0},
    {"float", 4, false, 0, 0},
    {"float32", 4, false, 0, 0},
    {"double", 8, false, 0, 0},
    {"float64", 8, false, 0, 0},
};

const ScalarType* FindType(std::string_view name) {
  for (const ScalarType& t : kTypes) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

struct Property {
  std::string name;
  const ScalarType* type = nullptr;
  const ScalarType* count_type = nullptr;  // set for a list
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  size_t body = 0;  // offset of the first byte after the end_header line
};

// an integer value of a PLY integer type (|value| < 2^32), in full
std::string Integer(double value) { return std::to_string(static_cast<int64_t>(value)); }

// "format ascii|binary_little_endian|binary_big_endian 1.0"
Encoding ReadFormat(const std::vector<std::string_view>& w, std::string_view line,
                    const std::string& where) {
  if (w.size() != 3 || w[2] != "1.0") {
    throw MeshError(where + "expected \"format ascii|binary_little_endian|binary_big_endian " +
                    "1.0\", got " + Quote(line));
  }
  if (w[1] == "ascii") return Encoding::kAscii;
  if (w[1] == "binary_little_endian") return Encoding::kLittleEndian;
  if (w[1] == "binary_big_endian") return Encoding::kBigEndian;
  throw MeshError(where + "unknown format " + Quote(w[1]));
}

// "element NAME COUNT", appended to h
void ReadElement(const std::vector<std::string_view>& w, std::string_view line,
                 const std::string& where, Header* h) {
  uint64_t count = 0;
  const auto [end_count, ec] = w.size() == 3
                                   ? std::from_chars(w[2].data(), w[2].data() + w[2].size(), count)
                                   : std::from_chars_result{nullptr, std::errc::invalid_argument};
  if (w.size() != 3 || ec != std::errc() || end_count != w[2].data() + w[2].size() ||
      count > std::numeric_limits<int32_t>::max()) {
    throw MeshError(where + "expected \"element NAME COUNT\" with a count from 0 to " +
                    "2147483647, got " + Quote(line));
  }
  for (const Element& e : h->elements) {
    if (e.name == w[1]) throw MeshError(where + "element " + Quote(w[1]) + " declared twice");
  }
  h->elements.push_back({std::string(w[1]), count, {}});
}

// "property TYPE NAME" or "property list TYPE TYPE NAME", appended to the last element
void ReadProperty(const std::vector<std::string_view>& w, std::string_view line,
                  const std::string& where, Header* h) {
  if (h->elements.empty()) throw MeshError(where + "property before any element");
  Property p;
  if (w.size() == 5 && w[1] == "list") {
    p.count_type = FindType(w[2]);
    p.type = FindType(w[3]);
    p.name = w[4];
    if (p.count_type == nullptr || !p.count_type->integer) {
      throw MeshError(where + "list count type " + Quote(w[2]) +
                      ": expected an integer type (uchar, int, ...)");
    }
  } else if (w.size() == 3) {
    p.type = FindType(w[1]);
    p.name = w[2];
  } else {
    throw MeshError(where + "expected \"property TYPE NAME\" or \"property list TYPE TYPE " +
                    "NAME\", got " + Quote(line));
  }
  if (p.type == nullptr) {
    throw MeshError(where + "unknown type in " + Quote(line) +
                    " (expected char, uchar, short, ushort, int, uint, float, double or "
                    "int8 ... float64)");
  }
  h->elements.back().properties.push_back(p);
}

Header ReadHeader(const std::string& bytes) {
  Header h;
  size_t at = 0;
  int line_number = 0;
  bool have_format = false;
  while (true) {
    // the next line, within the first 64 KiB
    const size_t end = bytes.find('\n', at);
    if (end == std::string::npos || end >= kMaxPlyHeaderBytes) {
      throw MeshError("PLY header without an end_header line in its first 64 KiB");
    }
    std::string_view line(bytes.data() + at, end - at);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    at = end + 1;
    ++line_number;
    const std::vector<std::string_view> w = Words(line);
    const std::string where = "PLY header line " + std::to_string(line_number) + ": ";
    // its keyword
    if (line_number == 1) {
      if (w.size() != 1 || w[0].size() != 3 || !LooksLikePly(std::string(w[0]))) {
        throw MeshError(where + "expected \"ply\", got " + Quote(line));
      }
    } else if (w.empty() || w[0] == "comment" || w[0] == "obj_info") {
      continue;
    } else if (w[0] == "end_header") {
      if (!have_format) throw MeshError(where + "end_header before the format line");
      h.body = at;
      return h;
    } else if (w[0] == "format") {
      h.encoding = ReadFormat(w, line, where);
      have_format = true;
    } else if (w[0] == "element") {
      ReadElement(w, line, where, &h);
    } else if (w[0] == "property") {
      ReadProperty(w, line, where, &h);
    } else {
      throw MeshError(where + "unknown keyword " + Quote(w[0]));
    }
  }
}

// where a value is, for messages: "PLY element face 3, vertex_indices"
struct Where {
  const std::string* element;
  uint64_t index;
  const std::string* property;
  std::string ToString() const {
    return "PLY element " + *element + " " + std::to_string(index) + ", " + *property;
  }
};

// the values of the body, in order: ASCII tokens or binary scalars
class BodyReader {
 public:
  BodyReader(const std::string& bytes, size_t offset, Encoding encoding)
      : data_(bytes.data()), size_(bytes.size()), at_(offset), encoding_(encoding) {}

  // an upper bound on the values left of at least `bytes_each` bytes
  // (ASCII: a character and a separator each, the last one without)
  uint64_t Fits(uint64_t bytes_each) const {
    const uint64_t left = size_ - at_;
    if (encoding_ == Encoding::kAscii) return (left + 1) / 2;
    return bytes_each == 0 ? left : left / bytes_each;
  }

  // the next value as `type`
  double Read(const ScalarType& type, const Where& where) {
    if (encoding_ == Encoding::kAscii) return ReadText(type, where);
    if (size_ - at_ < static_cast<size_t>(type.bytes)) {
      throw MeshError(where.ToString() + ": the file ends before this value");
    }
    unsigned char b[8];
    std::memcpy(b, data_ + at_, type.bytes);
    at_ += type.bytes;
    if (encoding_ == Encoding::kBigEndian) std::reverse(b, b + type.bytes);
    const auto get = [&b](auto value) {
      std::memcpy(&value, b, sizeof(value));
      return static_cast<double>(value);
    };
    if (!type.integer) return type.bytes == 4 ? get(float{}) : get(double{});
    const bool is_signed = type.min < 0;
    if (type.bytes == 1) return is_signed ? get(int8_t{}) : get(uint8_t{});
    if (type.bytes == 2) return is_signed ? get(int16_t{}) : get(uint16_t{});
    return is_signed ? get(int32_t{}) : get(uint32_t{});
  }

 private:
  double ReadText(const ScalarType& type, const Where& where) {
    const auto space = [](char c) {
      return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
    };
    while (at_ < size_ && space(data_[at_])) ++at_;
    const size_t start = at_;
    while (at_ < size_ && !space(data_[at_])) ++at_;
    const std::string_view token(data_ + start, at_ - start);
    if (token.empty()) throw MeshError(where.ToString() + ": the file ends before this value");
    const char* first = token.data();
    const char* last = first + token.size();
    if (type.integer) {
      int64_t value = 0;
      const auto [end, ec] = std::from_chars(first, last, value);
      if (ec != std::errc() || end != last || value < type.min || value > type.max) {
        throw MeshError(where.ToString() + ": expected an integer " + type.name + " (" +
                        Integer(type.min) + " to " + Integer(type.max) + "), got " + Quote(token));
      }
      return static_cast<double>(value);
    }
    double value = 0;
    const auto [end, ec] = std::from_chars(first, last, value);
    // out of range: from_chars leaves value alone; the magnitude is what matters
    if (ec == std::errc::result_out_of_range && end == last) {
      return token[0] == '-' ? -std::numeric_limits<double>::infinity()
                             : std::numeric_limits<double>::infinity();
    }
    if (ec != std::errc() || end != last) {
      throw MeshError(where.ToString() + ": expected a number, got " + Quote(token));
    }
    return value;
  }

  const char* data_;
  size_t size_;
  size_t at_;
  Encoding encoding_;
};

bool IsFaceList(const Property& p) {
  return p.count_type != nullptr && (p.name == "vertex_indices" || p.name == "vertex_index");
}

// the elements and properties the geometry is read from
struct Geometry {
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  int xyz[3] = {-1, -1, -1};  // the vertex element's x, y and z properties
  int indices = -1;           // the face element's vertex_indices property
  uint64_t num_vertices = 0;
  uint64_t max_triangles = 0;
};

// the vertex element's x, y and z; checks its count against the limit
void FindVertexProperties(const Element& e, uint64_t max_triangles, Geometry* g) {
  const uint64_t max_vertices = 3 * max_triangles;
  g->vertex = &e;
  for (int k = 0; k < 3; ++k) {
    const char* axis = k == 0 ? "x" : k == 1 ? "y" : "z";
    for (size_t i = 0; i < e.properties.size(); ++i) {
      if (e.properties[i].name == axis) g->xyz[k] = static_cast<int>(i);
    }
    if (g->xyz[k] < 0 || e.properties[g->xyz[k]].count_type != nullptr) {
      throw MeshError(std::string("PLY element vertex: no scalar property ") + axis);
    }
  }
  if (e.count > max_vertices) {
    throw MeshError("PLY element vertex: " + std::to_string(e.count) +
                    " vertices, more than the limit of " + std::to_string(max_vertices) +
                    " (3 x the limit of " + std::to_string(max_triangles) + " triangles)");
  }
}

// the face element's list of vertex indices; checks its count against the limit
void FindFaceProperties(const Element& e, uint64_t max_triangles, Geometry* g) {
  g->face = &e;
  for (size_t i = 0; i < e.properties.size(); ++i) {
    if (IsFaceList(e.properties[i])) g->indices = static_cast<int>(i);
  }
  if (g->indices < 0) throw MeshError("PLY element face: no list property vertex_indices");
  if (!e.properties[g->indices].type->integer) {
    throw MeshError("PLY element face: vertex_indices of type " +
                    std::string(e.properties[g->indices].type->name) +
                    ": expected an integer type");
  }
  if (e.count > max_triangles) {
    throw MeshError("PLY element face: " + std::to_string(e.count) +
                    " faces, more than the limit of " + std::to_string(max_triangles) +
                    " triangles");
  }
}

// the elements the geometry needs, checked against the header
Geometry FindGeometry(const Header& h, const MeshImportOptions& options) {
  Geometry g;
  g.max_triangles = static_cast<uint64_t>(std::max(options.max_triangles, 0));
  for (const Element& e : h.elements) {
    if (e.name == "tristrips" && e.count > 0) {
      throw MeshError("PLY element tristrips: not supported (write faces)");
    }
    if (e.name == "vertex") {
      FindVertexProperties(e, g.max_triangles, &g);
    } else if (e.name == "face") {
      FindFaceProperties(e, g.max_triangles, &g);
    }
  }
  if (g.face == nullptr || g.face->count == 0) throw MeshError("no triangles (empty geometry)");
  g.num_vertices = g.vertex != nullptr ? g.vertex->count : 0;
  return g;
}

// the geometry read from the body
struct Polygons {
  std::vector<float> positions;  // 3 per vertex
  std::vector<uint32_t> sizes;   // vertices of each polygon
  std::vector<uint32_t> indices;
  uint64_t triangles = 0;  // after triangulation
};

// checks that e.count instances of `e` fit in the rest of the file
void CheckElementFits(const Header& h, const BodyReader& body, const Element& e) {
  // every instance takes at least this many bytes: the element count must fit
  uint64_t bytes_each = 0;
  for (const Property& p : e.properties) {
    bytes_each += p.count_type != nullptr ? p.count_type->bytes : p.type->bytes;
  }
  const uint64_t fits =
      h.encoding == Encoding::kAscii ? body.Fits(1) / e.properties.size() : body.Fits(bytes_each);
  if (e.count > fits) {
    throw MeshError("PLY element " + e.name + ": " + std::to_string(e.count) +
                    " declared, more than the rest of the file can hold");
  }
}

// a scalar property; a vertex coordinate goes to p_V
void ReadScalar(BodyReader& body, const Geometry& g, const Element& e, size_t k, const Where& where,
                float p_V[3]) {
  const double value = body.Read(*e.properties[k].type, where);
  if (&e != g.vertex) return;
  for (int axis = 0; axis < 3; ++axis) {
    if (g.xyz[axis] != static_cast<int>(k)) continue;
    // (a double beyond the float range must not be converted)
    if (!(std::abs(value) <= std::numeric_limits<float>::max())) {
      throw MeshError(where.ToString() + ": " + FormatNumber(value) + ", not a finite float");
    }
    p_V[axis] = static_cast<float>(value);
  }
}

// a list property; the face's vertex indices (3 or more) become a polygon
void ReadList(BodyReader& body, const Geometry& g, const Element& e, size_t k, const Where& where,
              Polygons* out) {
  const Property& p = e.properties[k];
  const double length = body.Read(*p.count_type, where);
  if (length < 0 || static_cast<uint64_t>(length) > body.Fits(p.type->bytes)) {
    throw MeshError(where.ToString() + ": a list of " + Integer(length) +
                    " values, more than the rest of the file holds");
  }
  const auto n = static_cast<uint32_t>(length);
  const bool polygon = &e == g.face && static_cast<int>(k) == g.indices && n >= 3;
  if (polygon) {
    out->triangles += n - 2;
    if (out->triangles > g.max_triangles) {
      throw MeshError("PLY element face: more than the limit of " +
                      std::to_string(g.max_triangles) + " triangles");
    }
    out->sizes.push_back(n);
  }
  for (uint32_t j = 0; j < n; ++j) {
    const double value = body.Read(*p.type, where);
    if (!polygon) continue;
    if (value < 0 || value >= static_cast<double>(g.num_vertices)) {
      throw MeshError(where.ToString() + ": vertex index " + Integer(value) + " out of range (" +
                      std::to_string(g.num_vertices) + " vertices)");
    }
    out->indices.push_back(static_cast<uint32_t>(value));
  }
}

// every element of the body in order, keeping the vertices and polygons
Polygons ReadBody(const std::string& bytes, const Header& h, const Geometry& g) {
  Polygons out;
  BodyReader body(bytes, h.body, h.encoding);
  for (const Element& e : h.elements) {
    if (e.properties.empty()) continue;  // nothing to read
    CheckElementFits(h, body, e);
    if (&e == g.vertex) out.positions.reserve(3 * e.count);
    if (&e == g.face) out.sizes.reserve(e.count);
    for (uint64_t i = 0; i < e.count; ++i) {
      float p_V[3] = {0, 0, 0};
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Where where{&e.name, i, &e.properties[k].name};
        if (e.properties[k].count_type == nullptr) {
          ReadScalar(body, g, e, k, where, p_V);
        } else {
          ReadList(body, g, e, k, where, &out);
        }
      }
      if (&e == g.vertex) out.positions.insert(out.positions.end(), p_V, p_V + 3);
    }
  }
  return out;
}

// the canonical text for assimp
std::string CanonicalPly(uint64_t num_vertices, const Polygons& polygons) {
  std::string out = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(num_vertices) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(polygons.sizes.size()) +
                    "\nproperty list uint uint vertex_indices\nend_header\n";
  out.reserve(out.size() + 40 * num_vertices + 12 * polygons.indices.size());
  const std::vector<float>& positions = polygons.positions;
  char text[64];
  for (size_t v = 0; v < positions.size(); v += 3) {
    const int n = std::snprintf(text, sizeof(text), "%.9g %.9g %.9g\n", positions[v],
                                positions[v + 1], positions[v + 2]);
    out.append(text, static_cast<size_t>(n));
  }
  size_t next = 0;
  for (const uint32_t n : polygons.sizes) {
    out += std::to_string(n);
    for (uint32_t j = 0; j < n; ++j) {
      out += ' ';
      out += std::to_string(polygons.indices[next++]);
    }
    out += '\n';
  }
  return out;
}

}  // namespace

bool LooksLikePly(const std::string& bytes) {
  const auto lower = [&bytes](size_t i) {
    return std::tolower(static_cast<unsigned char>(bytes[i]));
  };
  return bytes.size() >= 3 && lower(0) == 'p' && lower(1) == 'l' && lower(2) == 'y';
}

std::string NormalizePly(const std::string& bytes, const MeshImportOptions& options) {
  const Header h = ReadHeader(bytes);
  const Geometry g = FindGeometry(h, options);
  const Polygons polygons = ReadBody(bytes, h, g);
  if (polygons.sizes.empty()) throw MeshError("no triangles (empty geometry)");
  return CanonicalPly(g.num_vertices, polygons);
}

}  // namespace pathwarp
