// Text helpers of the mesh readers (ply_reader.cc, obj_reader.cc,
// stl_reader.cc): words of a line, a quoted, printable excerpt of a file's
// text for messages, and a coordinate as assimp stores it. Private to sim.
#ifndef PATHWARP_SIM_SRC_MESH_TEXT_H_
#define PATHWARP_SIM_SRC_MESH_TEXT_H_

#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "pathwarp/sim/mesh_import.h"

namespace pathwarp {

// the words of `line`, split at spaces and tabs
inline std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// `text` in double quotes, at most 40 characters, unprintable ones as '?'
inline std::string Quote(std::string_view text) {
  std::string out = "\"";
  for (const char c : text.substr(0, 40)) {
    out += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  }
  return out + (text.size() > 40 ? "...\"" : "\"");
}

// A coordinate `word` (a leading '+' allowed): a number, finite as a float,
// rounded to float as assimp stores it; else a MeshError that begins with
// where() (e.g. "OBJ line 4: "). `where` is called only on the error path, so
// a reader's message prefix costs nothing while the numbers are good.
template <class WherePrefix>
double FloatCoordinate(std::string_view word, const WherePrefix& where) {
  if (word.size() > 1 && word.front() == '+') word.remove_prefix(1);
  double value = 0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (end != word.data() + word.size() ||
      (ec != std::errc() && ec != std::errc::result_out_of_range)) {
    throw MeshError(where() + "expected a number, got " + Quote(word));
  }
  if (ec == std::errc::result_out_of_range || !std::isfinite(value) ||
      std::abs(value) > std::numeric_limits<float>::max()) {
    throw MeshError(where() + Quote(word) + ", not a finite float");
  }
  return static_cast<float>(value);
}

}  // namespace pathwarp

#endif  // PATHWARP_SIM_SRC_MESH_TEXT_H_
