// A deterministic split of N items (validation samples, batch scenarios) into
// contiguous blocks, one per shard (`--shard I/N`, as Slurm array tasks
// count: 1-based). Shard outputs are combined with `pathwarp merge`.
#ifndef PATHWARP_TOOLS_SHARD_H_
#define PATHWARP_TOOLS_SHARD_H_

#include <string>

namespace pathwarp {

// shard `index` (0-based) of `count` holds items [begin(n), end(n)) of n
struct Shard {
  int index = 0;
  int count = 1;
  int begin(int n) const;
  int end(int n) const;
};

// Parses "I/N" (1-based I in 1..N): returns the 0-based shard; throws
// std::invalid_argument with a message naming the text otherwise.
Shard ParseShard(const std::string& text);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_SHARD_H_
