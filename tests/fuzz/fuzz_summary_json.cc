// Fuzz target: the reader of a batch's summary.json (ReadBatchSummaryJson:
// pathwarp merge of --shard folders, and pathwarp report through
// ReadBatchSummary), and the summaries written back from what it reads. Any
// input either reads or is rejected with InputError.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "pathwarp/tools/batch.h"
#include "pathwarp/tools/batch_shards.h"
#include "pathwarp/tools/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = pathwarp::fuzz::WriteInput(data, size, ".json");
  try {
    const pathwarp::BatchSummary s = pathwarp::ReadBatchSummaryJson(path);
    (void)pathwarp::BatchSummaryJson(s.rows);
    (void)pathwarp::BatchSummaryCsv(s.rows);
    (void)pathwarp::BatchSummaryTable(s.rows);
  } catch (const pathwarp::InputError&) {
  }
  return 0;
}
