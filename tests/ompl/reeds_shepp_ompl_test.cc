// pathwarp's Reeds-Shepp distance against OMPL's independent implementation
// (ompl::base::ReedsSheppStateSpace, Debian's libompl-dev) on random and on
// degenerate pose pairs. OMPL is linked only into this program; the planner
// library does not use it.
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/reeds_shepp.h"

namespace pathwarp {
namespace {

// OMPL's Reeds-Shepp length from `from` to `to` for `radius`
class OmplReedsShepp {
 public:
  explicit OmplReedsShepp(double radius)
      : space_(std::make_shared<ompl::base::ReedsSheppStateSpace>(radius)),
        a_(space_),
        b_(space_) {}

  double Distance(const Pose2& from, const Pose2& to) {
    a_->setXY(from.x, from.y);
    a_->setYaw(from.heading);
    b_->setXY(to.x, to.y);
    b_->setYaw(to.heading);
    return space_->distance(a_.get(), b_.get());
  }

 private:
  std::shared_ptr<ompl::base::ReedsSheppStateSpace> space_;
  ompl::base::ScopedState<ompl::base::SE2StateSpace> a_, b_;
};

void ExpectSameDistance(const Pose2& from, const Pose2& to, double radius, OmplReedsShepp* ompl,
                        int k) {
  const double ours = ReedsSheppDistance(from, to, radius);
  const double theirs = ompl->Distance(from, to);
  ASSERT_NEAR(ours, theirs, 1e-6) << "pair " << k << ": (" << from.x << ", " << from.y << ", "
                                  << from.heading << ") -> (" << to.x << ", " << to.y << ", "
                                  << to.heading << "), radius " << radius;
}

TEST(ReedsSheppOmpl, SameDistanceOnRandomPairs) {
  for (const double radius : {0.3, 1.0, 4.5}) {
    SCOPED_TRACE(radius);
    OmplReedsShepp ompl(radius);
    std::mt19937_64 rng(20);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int k = 0; k < 4000; ++k) {
      // near (within 2 radii, where the CCC and CCCC words win) and far
      const double extent = radius * (k % 2 ? 2.0 : 12.0);
      const Pose2 from{extent * unit(rng), extent * unit(rng), kPi * unit(rng)};
      const Pose2 to{extent * unit(rng), extent * unit(rng), kPi * unit(rng)};
      ExpectSameDistance(from, to, radius, &ompl, k);
    }
  }
}

TEST(ReedsSheppOmpl, SameDistanceOnDegeneratePairs) {
  // goals on a grid of whole radii with headings in multiples of pi/4 (ties
  // between words, zero-length segments, goals on the turning circles)
  const double radius = 1.0;
  OmplReedsShepp ompl(radius);
  int k = 0;
  for (int ix = -4; ix <= 4; ++ix) {
    for (int iy = -4; iy <= 4; ++iy) {
      for (int ih = -3; ih <= 4; ++ih) {
        const Pose2 to{0.5 * ix, 0.5 * iy, 0.25 * kPi * ih};
        ExpectSameDistance(Pose2{}, to, radius, &ompl, k++);
      }
    }
  }
}

}  // namespace
}  // namespace pathwarp
