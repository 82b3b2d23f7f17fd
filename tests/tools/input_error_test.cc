#include "pathwarp/tools/input_error.h"

#include <gtest/gtest.h>

namespace pathwarp {
namespace {

TEST(InputErrorTest, MessageFormat) {
  EXPECT_STREQ(
      InputError("s/x.yaml", "vehicle.tractor.wheelbase", "expected a positive number", 12).what(),
      "s/x.yaml:12: vehicle.tractor.wheelbase: expected a positive number");
  const InputError e("s/x.yaml", "", "cannot open: No such file or directory");
  EXPECT_STREQ(e.what(), "s/x.yaml: cannot open: No such file or directory");
  EXPECT_EQ(e.file(), "s/x.yaml");
  EXPECT_EQ(e.line(), 0);
  EXPECT_STREQ(InputError("f", "k", "two\nlines").what(), "f: k: two lines");
}

}  // namespace
}  // namespace pathwarp
