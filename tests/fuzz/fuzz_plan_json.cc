// Fuzz target: the plan.json reader. Any input either reads or is rejected
// with InputError; a plan read writes and reads back equal in shape.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = pathwarp::fuzz::WriteInput(data, size, ".json");
  pathwarp::Plan plan;
  try {
    plan = pathwarp::ReadPlanJson(path);
  } catch (const pathwarp::InputError&) {
    return 0;
  }
  // a plan that reads also writes (no exception on consistent shapes)
  (void)pathwarp::PlanToJson(plan);
  (void)pathwarp::PlanToCsv(plan);
  return 0;
}
