// Text helpers of the mesh readers (ply_reader.cc, obj_reader.cc): words of
// a line, and a quoted, printable excerpt of a file's text for messages.
// Private to sim.
#ifndef PATHWARP_SIM_SRC_MESH_TEXT_H_
#define PATHWARP_SIM_SRC_MESH_TEXT_H_

#include <cctype>
#include <string>
#include <string_view>
#include <vector>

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

}  // namespace pathwarp

#endif  // PATHWARP_SIM_SRC_MESH_TEXT_H_
