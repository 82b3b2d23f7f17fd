// Fuzz target: the regression baseline reader (batch --baseline; the JSON of
// per-scenario report figures). Any input either reads or is rejected with
// InputError.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "pathwarp/tools/batch.h"
#include "pathwarp/tools/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = pathwarp::fuzz::WriteInput(data, size, ".json");
  try {
    const pathwarp::Baseline baseline = pathwarp::ReadBaseline(path);
    (void)pathwarp::BaselineToJson(baseline);
  } catch (const pathwarp::InputError&) {
  }
  return 0;
}
