#include "pathwarp/tools/shard.h"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace pathwarp {

int Shard::begin(int n) const { return static_cast<int>(static_cast<int64_t>(n) * index / count); }
int Shard::end(int n) const {
  return static_cast<int>(static_cast<int64_t>(n) * (index + 1) / count);
}

Shard ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  const auto bad = [&text](const std::string& why) {
    return std::invalid_argument("expected I/N with 1 <= I <= N, got \"" + text + "\"" + why);
  };
  if (slash == std::string::npos || slash == 0 || slash + 1 >= text.size() ||
      text.find_first_not_of("0123456789/") != std::string::npos ||
      text.find('/', slash + 1) != std::string::npos || text.size() > 15) {
    throw bad("");
  }
  const long i = std::stol(text.substr(0, slash));
  const long n = std::stol(text.substr(slash + 1));
  if (n < 1 || i < 1 || i > n || n > 1000000) throw bad(i > n ? " (I > N)" : "");
  return Shard{static_cast<int>(i - 1), static_cast<int>(n)};
}

}  // namespace pathwarp
