// `pathwarp batch --shard I/N` and `pathwarp merge` of batch outputs: a
// shard's summary.json is the batch summary (batch.h BatchSummaryJson) of
// its block of the scenario files plus {"shard": {index (1-based), count,
// files}}; merging every shard of one run gives the rows a single run has,
// in the single run's order.
#ifndef PATHWARP_TOOLS_BATCH_SHARDS_H_
#define PATHWARP_TOOLS_BATCH_SHARDS_H_

#include <optional>
#include <string>
#include <vector>

#include "pathwarp/tools/batch.h"
#include "pathwarp/tools/shard.h"

namespace pathwarp {

struct BatchSummary {
  std::vector<BatchRow> rows;  // wall_time_s is not in the file (0)
  std::optional<Shard> shard;
  int files = 0;  // scenario files of the whole run (shards only)
};

// summary.json of a shard: `rows` are shard's block of `files` scenario files
std::string ShardSummaryJson(const std::vector<BatchRow>& rows, const Shard& shard, int files);

// Reads a summary.json back. Throws InputError naming the file and key.
BatchSummary ReadBatchSummaryJson(const std::string& path);

// Combines the shards of one run (same count and number of files, each
// shard once, all present, each with its block's number of rows) into the
// rows of the whole run. Throws InputError naming the offending file.
std::vector<BatchRow> MergeBatchSummaries(const std::vector<BatchSummary>& shards,
                                          const std::vector<std::string>& paths);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_BATCH_SHARDS_H_
