#include "stl_reader.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mesh_text.h"

namespace pathwarp {
namespace {

static_assert(std::endian::native == std::endian::little, "binary STL is little endian");

constexpr size_t kBinaryHeaderBytes = 84;  // 80 bytes of header, the face count
constexpr size_t kBinaryFacetBytes = 50;   // normal, 3 vertices (12 floats), 2 attribute bytes

// options.max_triangles, within what int vertex indices hold (3 per facet)
long MaxFacets(const MeshImportOptions& options) {
  return std::clamp<long>(options.max_triangles, 0, std::numeric_limits<int>::max() / 3);
}

bool IsBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v' || c == '\0' || c == '\n';
}

// `word` quoted, or "the end of the file" when there is none
std::string Got(std::string_view word) {
  return word.empty() ? std::string("the end of the file") : Quote(word);
}

// The words of an ASCII STL, with their line numbers. Blanks: spaces, tabs,
// line ends, form feeds and NUL bytes (some writers pad with them).
class WordReader {
 public:
  explicit WordReader(std::string_view text) : text_(text) {}

  // the next word, empty at the end of the text
  std::string_view Next() { return Take(true); }
  // the next word when it is on the current line, else empty
  std::string_view NextOnLine() { return Take(false); }
  // skips what is left of the current line
  void SkipLine() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  // "STL line N: " of the last word taken
  std::string Where() const { return "STL line " + std::to_string(word_line_) + ": "; }

 private:
  std::string_view Take(bool across_lines) {
    while (pos_ < text_.size() && IsBlank(text_[pos_])) {
      if (text_[pos_] == '\n') {
        if (!across_lines) break;
        ++line_;
      }
      ++pos_;
    }
    const size_t start = pos_;
    while (pos_ < text_.size() && !IsBlank(text_[pos_])) ++pos_;
    word_line_ = line_;
    return text_.substr(start, pos_ - start);
  }

  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 1, word_line_ = 1;
};

// the ASCII grammar of stl_reader.h
class AsciiStl {
 public:
  AsciiStl(std::string_view text, const MeshImportOptions& options)
      : words_(text), max_triangles_(MaxFacets(options)) {}

  std::vector<MeshFilePart> Read() {
    std::vector<MeshFilePart> parts;
    std::string_view word = words_.Next();  // "solid": the caller checked
    while (!word.empty()) {
      if (word != "solid") {
        throw MeshError(words_.Where() + "expected \"solid\" or the end of the file, got " +
                        Quote(word));
      }
      parts.push_back(ReadSolid());
      word = words_.Next();
    }
    if (facets_ > max_triangles_) {
      throw MeshError(std::to_string(facets_) + " triangles, more than the limit of " +
                      std::to_string(max_triangles_));
    }
    return parts;
  }

 private:
  // after "solid": its name, facets, and "endsolid" or the end of the file
  MeshFilePart ReadSolid() {
    MeshFilePart part;
    part.name = std::string(words_.NextOnLine());
    words_.SkipLine();
    for (;;) {
      const std::string_view word = words_.Next();
      if (word.empty()) return part;  // no endsolid at the end: accepted, as by assimp
      if (word == "endsolid") break;
      if (word != "facet") {
        throw MeshError(words_.Where() + "expected \"facet\" or \"endsolid\", got " + Quote(word));
      }
      ReadFacet(&part);
    }
    words_.SkipLine();  // the name after endsolid
    return part;
  }

  // after "facet": normal, [outer loop], three vertices, [endloop], endfacet
  void ReadFacet(MeshFilePart* part) {
    Expect("normal", "after \"facet\"");
    for (int k = 0; k < 3; ++k) Number();  // checked, unused (assimp's normals are not used)
    std::string_view word = words_.Next();
    const bool loop = word == "outer";
    if (loop) {
      Expect("loop", "after \"outer\"");
      word = words_.Next();
    }
    Eigen::Vector3d v[3];
    for (int k = 0; k < 3; ++k) {
      if (word != "vertex") {
        throw MeshError(words_.Where() + "expected \"vertex\" (" + std::to_string(k + 1) +
                        " of the facet's 3), got " + Got(word));
      }
      for (int i = 0; i < 3; ++i) v[k][i] = Number();
      word = words_.Next();
    }
    if (loop) {
      if (word != "endloop") {
        throw MeshError(words_.Where() + "expected \"endloop\" after the facet's 3 vertices, got " +
                        Got(word));
      }
      word = words_.Next();
    }
    if (word != "endfacet") {
      throw MeshError(words_.Where() + "expected \"endfacet\", got " + Got(word));
    }
    if (++facets_ > max_triangles_) return;  // counted for the message, not kept
    const int first = static_cast<int>(part->vertices.size());
    part->vertices.insert(part->vertices.end(), {v[0], v[1], v[2]});
    part->triangles.push_back({first, first + 1, first + 2});
  }

  void Expect(std::string_view keyword, const char* context) {
    const std::string_view word = words_.Next();
    if (word != keyword) {
      throw MeshError(words_.Where() + "expected \"" + std::string(keyword) + "\" " + context +
                      ", got " + Got(word));
    }
  }

  double Number() {
    const std::string_view word = words_.Next();
    if (word.empty()) throw MeshError(words_.Where() + "expected a number, got " + Got(word));
    return FloatCoordinate(word, [this] { return words_.Where(); });
  }

  WordReader words_;
  long max_triangles_;
  long facets_ = 0;
};

// the facets of a binary STL of `count` facets whose size is right
std::vector<MeshFilePart> ReadBinary(std::string_view bytes, uint32_t count,
                                     const MeshImportOptions& options) {
  if (count > MaxFacets(options)) {
    throw MeshError(std::to_string(count) + " triangles, more than the limit of " +
                    std::to_string(MaxFacets(options)));
  }
  MeshFilePart part;
  part.vertices.reserve(3 * static_cast<size_t>(count));
  part.triangles.reserve(count);
  for (uint32_t f = 0; f < count; ++f) {
    const char* facet = bytes.data() + kBinaryHeaderBytes + kBinaryFacetBytes * f;
    float xyz[9];
    std::memcpy(xyz, facet + 12, sizeof(xyz));  // after the normal
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d v(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
      if (!v.allFinite()) {
        throw MeshError("binary STL facet " + std::to_string(f + 1) + ": vertex " +
                        std::to_string(k + 1) + " is not finite");
      }
      part.vertices.push_back(v);
    }
    const int first = static_cast<int>(3 * f);
    part.triangles.push_back({first, first + 1, first + 2});
  }
  std::vector<MeshFilePart> parts;
  parts.push_back(std::move(part));
  return parts;
}

// "solid" after leading blanks
bool StartsWithSolid(std::string_view bytes) {
  size_t i = 0;
  while (i < bytes.size() && IsBlank(bytes[i])) ++i;
  return bytes.substr(i, 5) == "solid";
}

// Not text, in the first 512 bytes: a control character other than tabs and
// line ends, or a NUL byte with anything but NULs and blanks after it (some
// writers pad an ASCII file with NULs; a binary header is often NULs and then
// the face count and facets).
bool LooksBinary(std::string_view bytes) {
  bool nul = false;
  for (const char c : bytes.substr(0, 512)) {
    if (c == '\0') {
      nul = true;
    } else if (nul ? !IsBlank(c) : static_cast<unsigned char>(c) < 0x20 && !IsBlank(c)) {
      return true;
    }
  }
  return false;
}

}  // namespace

std::vector<MeshFilePart> ReadStl(std::string_view bytes, const MeshImportOptions& options) {
  uint32_t count = 0;
  const bool has_count = bytes.size() >= kBinaryHeaderBytes;
  if (has_count) std::memcpy(&count, bytes.data() + 80, sizeof(count));
  const uint64_t binary_size = kBinaryHeaderBytes + uint64_t{kBinaryFacetBytes} * count;
  if (has_count && binary_size == bytes.size()) return ReadBinary(bytes, count, options);
  // assimp's size test for binary, in 32 bits: 2^31 + 1 faces "fit" 134 bytes
  const uint32_t wrapped =
      static_cast<uint32_t>(kBinaryHeaderBytes) + static_cast<uint32_t>(kBinaryFacetBytes) * count;
  if (has_count && wrapped == bytes.size()) {
    throw MeshError("binary STL: the face count " + std::to_string(count) +
                    " does not match the file size of " + std::to_string(bytes.size()) + " bytes");
  }
  std::string binary = "shorter than a binary STL's 84 bytes";
  if (has_count) {
    binary = "a binary STL of " + std::to_string(count) + " faces (the count at byte 80) has " +
             std::to_string(binary_size) + " bytes, this file " + std::to_string(bytes.size());
  }
  if (StartsWithSolid(bytes)) {
    // many binary writers start the header with "solid" too
    if (!LooksBinary(bytes)) return AsciiStl(bytes, options).Read();
    throw MeshError("cannot read mesh: the file starts with \"solid\" but is not text, and " +
                    binary);
  }
  throw MeshError("cannot read mesh: not an STL file: " + binary +
                  ", and an ASCII STL starts with \"solid\"");
}

}  // namespace pathwarp
