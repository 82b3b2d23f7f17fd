#include "pathwarp/planner/vehicle_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "pathwarp/planner/body_geometry.h"
#include "pathwarp/planner/jacobian_checker.h"
#include "pathwarp/planner/math_util.h"

namespace pathwarp {
namespace {

// ---------------------------------------------------------------- variants

struct Unicycle {
  static std::unique_ptr<KinematicModel> Make() { return std::make_unique<UnicycleModel>(2.0); }
};
struct Car {
  static std::unique_ptr<KinematicModel> Make() {
    return std::make_unique<TractorTrailerModel>(26.5, std::vector<TractorTrailerModel::Trailer>{});
  }
};
struct CarOneTrailer {  // the paper's docking vehicle
  static std::unique_ptr<KinematicModel> Make() {
    return std::make_unique<TractorTrailerModel>(
        26.5, std::vector<TractorTrailerModel::Trailer>{{12.25, 39, false}});
  }
};
struct CarTwoTrailersNegativeHitch {  // gooseneck-style hitch in front of the axle
  static std::unique_ptr<KinematicModel> Make() {
    return std::make_unique<TractorTrailerModel>(
        2.0, std::vector<TractorTrailerModel::Trailer>{{-0.4, 3.0, false}, {0.8, 2.5, false}});
  }
};
struct SteerableTrailer {
  static std::unique_ptr<KinematicModel> Make() {
    return std::make_unique<TractorTrailerModel>(
        26.5, std::vector<TractorTrailerModel::Trailer>{{12.25, 39, true}});
  }
};
struct ThreeTrailersMiddleSteers {
  static std::unique_ptr<KinematicModel> Make() {
    return std::make_unique<TractorTrailerModel>(
        3.0, std::vector<TractorTrailerModel::Trailer>{
                 {1.0, 4.0, false}, {-0.5, 3.5, true}, {0.7, 2.0, false}});
  }
};

template <typename T>
class VehicleModelTest : public ::testing::Test {
 protected:
  void SetUp() override { model_ = T::Make(); }

  // random state with moderate angles (away from the alpha = 90 deg singularity)
  Eigen::VectorXd RandomState(std::mt19937* rng) const {
    std::uniform_real_distribution<double> pos(-50, 50), ang(-1.2, 1.2);
    Eigen::VectorXd x(model_->num_states());
    for (int i = 0; i < x.size(); ++i) x[i] = i < 2 ? pos(*rng) : ang(*rng);
    return x;
  }
  Eigen::VectorXd RandomInput(std::mt19937* rng) const {
    std::uniform_real_distribution<double> d(-3, 3);
    Eigen::VectorXd u(model_->num_inputs());
    for (int i = 0; i < u.size(); ++i) u[i] = d(*rng);
    return u;
  }

  std::unique_ptr<KinematicModel> model_;
};

using Variants = ::testing::Types<Unicycle, Car, CarOneTrailer, CarTwoTrailersNegativeHitch,
                                  SteerableTrailer, ThreeTrailersMiddleSteers>;
TYPED_TEST_SUITE(VehicleModelTest, Variants);

TYPED_TEST(VehicleModelTest, JacobiansMatchCentralDifferences) {
  const KinematicModel& f = *this->model_;
  const int n = f.num_states(), m = f.num_inputs();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd x = this->RandomState(&rng), u = this->RandomInput(&rng);
    // NaN-seeded outputs: every entry must be written
    Eigen::MatrixXd A = Eigen::MatrixXd::Constant(n, n, NAN),
                    B = Eigen::MatrixXd::Constant(n, m, NAN);
    Eigen::VectorXd xdot = Eigen::VectorXd::Constant(n, NAN);
    f.Evaluate(x, u, xdot, &A, &B);
    ASSERT_TRUE(A.allFinite() && B.allFinite() && xdot.allFinite());

    auto flow_x = [&](const Eigen::VectorXd& xx) {
      Eigen::VectorXd y(n);
      f.Evaluate(xx, u, y, nullptr, nullptr);
      return y;
    };
    auto flow_u = [&](const Eigen::VectorXd& uu) {
      Eigen::VectorXd y(n);
      f.Evaluate(x, uu, y, nullptr, nullptr);
      return y;
    };
    const JacobianCheckResult ra = CheckJacobian(flow_x, x, A);
    EXPECT_TRUE(ra.ok) << "A " << ra.message;
    const JacobianCheckResult rb = CheckJacobian(flow_u, u, B);
    EXPECT_TRUE(rb.ok) << "B " << rb.message;
    // driftless and linear in u: x' = B u
    EXPECT_LT((xdot - B * u).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TYPED_TEST(VehicleModelTest, NamesMatchDimensions) {
  EXPECT_EQ(static_cast<int>(this->model_->StateNames().size()), this->model_->num_states());
  EXPECT_EQ(static_cast<int>(this->model_->InputNames().size()), this->model_->num_inputs());
  EXPECT_EQ(this->model_->InputScale().size(), this->model_->num_inputs());
}

// -------------------------------------------------- physics of the recursion

// Every trailer axle moves only along its wheels: the lateral velocity of the
// axle midpoint (from differentiating BodyPose along the flow) vanishes.
TEST(TractorTrailerModel, AxlesRollWithoutSideSlip) {
  const TractorTrailerModel f(3.0, {{1.0, 4.0, false}, {-0.5, 3.5, true}, {0.7, 2.0, false}});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ang(-1.0, 1.0);
  const int n = f.num_states();
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd x(n), u(f.num_inputs()), xdot(n);
    for (int i = 0; i < n; ++i) x[i] = ang(rng);
    for (int i = 0; i < u.size(); ++i) u[i] = 2 * ang(rng);
    f.Evaluate(x, u, xdot, nullptr, nullptr);
    for (int body = 0; body < f.num_bodies(); ++body) {
      Eigen::Matrix<double, 2, Eigen::Dynamic> dp(2, n);
      Eigen::Vector2d p;
      double heading;
      f.BodyPose(x, body, &p, &heading, &dp);
      const Eigen::Vector2d v = dp * xdot;
      double wheel = heading;  // wheel direction in the world
      if (body > 0 && f.trailer_steering_index(body) >= 0)
        wheel += x[f.trailer_steering_index(body)];
      const Eigen::Vector2d lateral(-std::sin(wheel), std::cos(wheel));
      EXPECT_NEAR(lateral.dot(v), 0.0, 1e-12) << "body " << body;
    }
  }
}

// The paper's closed form for one trailer (paper-notes section 5).
TEST(TractorTrailerModel, MatchesThePapersOneTrailerEquation) {
  const double L = 26.5, d = 12.25, l = 39;
  const TractorTrailerModel f(L, {{d, l, false}});
  Eigen::VectorXd x(5), u(2), xdot(5);
  x << 3, -2, 0.4, 0.9, 0.2;
  u << 1.7, -0.3;
  f.Evaluate(x, u, xdot, nullptr, nullptr);
  const double c3 = std::cos(x[2]), s3 = std::sin(x[2]), c4 = std::cos(x[3]), s4 = std::sin(x[3]);
  const double c5 = std::cos(x[4]), s5 = std::sin(x[4]);
  const double th5 =
      ((c3 * s4 - (d / L) * s3 * c4) * c5 - (c3 * c4 + (d / L) * s3 * s4) * s5) * u[0] / l;
  EXPECT_NEAR(xdot[0], u[0] * c3 * c4, 1e-14);
  EXPECT_NEAR(xdot[1], u[0] * c3 * s4, 1e-14);
  EXPECT_NEAR(xdot[2], u[1], 1e-14);
  EXPECT_NEAR(xdot[3], u[0] * s3 / L, 1e-14);
  EXPECT_NEAR(xdot[4], th5, 1e-14);
}

TEST(TractorTrailerModel, HitchPositionsFollowTheGeometry) {
  const TractorTrailerModel f(2.0, {{-0.4, 3.0, false}, {0.8, 2.5, false}});
  Eigen::VectorXd x(6);
  x << 1, 2, 0.1, 0.5, -0.3, 0.2;
  Eigen::Vector2d p1, p2;
  f.BodyPose(x, 1, &p1, nullptr);
  f.BodyPose(x, 2, &p2, nullptr);
  const Eigen::Vector2d h1 =
      Eigen::Vector2d(1, 2) + 0.4 * Eigen::Vector2d(std::cos(0.5), std::sin(0.5));
  EXPECT_NEAR((p1 - (h1 - 3.0 * Eigen::Vector2d(std::cos(-0.3), std::sin(-0.3)))).norm(), 0, 1e-14);
  const Eigen::Vector2d h2 = p1 - 0.8 * Eigen::Vector2d(std::cos(-0.3), std::sin(-0.3));
  EXPECT_NEAR((p2 - (h2 - 2.5 * Eigen::Vector2d(std::cos(0.2), std::sin(0.2)))).norm(), 0, 1e-14);
}

TEST(TractorTrailerModel, BodyPoseJacobianMatchesCentralDifferences) {
  const TractorTrailerModel f(3.0, {{1.0, 4.0, false}, {-0.5, 3.5, true}, {0.7, 2.0, false}});
  Eigen::VectorXd x(f.num_states());
  x << 1, 2, 0.1, 0.5, -0.3, 0.2, 0.7, 0.25;
  for (int body = 0; body < f.num_bodies(); ++body) {
    Eigen::Matrix<double, 2, Eigen::Dynamic> dp(2, f.num_states());
    Eigen::Vector2d p;
    f.BodyPose(x, body, &p, nullptr, &dp);
    auto fn = [&](const Eigen::VectorXd& xx) {
      Eigen::Vector2d q;
      f.BodyPose(xx, body, &q, nullptr);
      return Eigen::VectorXd(q);
    };
    const JacobianCheckResult r = CheckJacobian(fn, x, dp);
    EXPECT_TRUE(r.ok) << "body " << body << ": " << r.message;
  }
}

// The frames' overloads (the sines and cosines computed once per state) give
// exactly what the per-call ones give, for every body and body point.
TEST(TractorTrailerModel, FramesGiveExactlyThePerCallPoses) {
  const TractorTrailerModel f(3.0, {{1.0, 4.0, false}, {-0.5, 3.5, true}, {0.7, 2.0, false}});
  const int n = f.num_states();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-50, 50), ang(-3, 3), local(-2, 2);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x[i] = i < 2 ? pos(rng) : ang(rng);
    TractorTrailerModel::BodyFrames frames;
    f.Frames(x, &frames);
    for (int body = 0; body < f.num_bodies(); ++body) {
      Eigen::Vector2d p, q;
      double heading = NAN;
      Eigen::Matrix<double, 2, Eigen::Dynamic> dp(2, n), dq(2, n);
      f.BodyPose(x, body, &p, &heading, &dp);
      f.BodyPose(frames, x, body, &q, nullptr);
      f.BodyPoseJacobian(frames, body, dq);
      EXPECT_EQ(p, q) << "body " << body;
      EXPECT_EQ(dp, dq) << "body " << body;
      EXPECT_EQ(heading, x[f.heading_index(body)]);
      EXPECT_EQ(frames.e[body], Eigen::Vector2d(std::cos(heading), std::sin(heading)));

      const BodyPoint point{body, Eigen::Vector2d(local(rng), local(rng))};
      Eigen::Vector2d a, b, c;
      Eigen::Matrix<double, 2, Eigen::Dynamic> da(2, n), db(2, n);
      BodyPointPosition(f, point, x, &a, &da);
      BodyPointPosition(f, frames, point, x, &b, db);
      BodyPointPosition(f, frames, point, x, &c);
      EXPECT_EQ(a, b) << "body " << body;
      EXPECT_EQ(a, c) << "body " << body;
      EXPECT_EQ(da, db) << "body " << body;
      // and the point is where the body's pose puts it
      const Eigen::Vector2d e = frames.e[body], nrm(-e.y(), e.x());
      EXPECT_LT((a - (p + point.p_B.x() * e + point.p_B.y() * nrm)).norm(), 1e-12);
    }
  }
}

// A trailer without steered wheels is a steerable one held at alpha = +0:
// the rates and Jacobians agree bit for bit (the skipped sine and cosine of
// alpha included), at headings of -0, +0, +-pi and in between.
TEST(TractorTrailerModel, UnsteeredTrailerIsASteerableOneAtZeroExactly) {
  const TractorTrailerModel fixed(26.5, {{-12.25, 39, false}});
  const TractorTrailerModel steer(26.5, {{-12.25, 39, true}});
  const int n = fixed.num_states();  // steer: one more state (alpha) and input
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(-3, 3);
  const double special[] = {-0.0, 0.0, kPi, -kPi, 1.0};
  for (int trial = 0; trial < 60; ++trial) {
    Eigen::VectorXd x(n), xs(n + 1), u(2), us(3);
    x << ang(rng), ang(rng), ang(rng) / 4, ang(rng), ang(rng);
    if (trial < 25) {
      x[TractorTrailerModel::kHeading] = special[trial % 5];
      x[TractorTrailerModel::kHeading + 1] = special[trial / 5];
    }
    xs << x, 0.0;
    u << ang(rng), ang(rng);
    us << u, ang(rng);
    Eigen::VectorXd xdot(n), xsdot(n + 1);
    Eigen::MatrixXd A(n, n), As(n + 1, n + 1), B(n, 2), Bs(n + 1, 3);
    fixed.Evaluate(x, u, xdot, &A, &B);
    steer.Evaluate(xs, us, xsdot, &As, &Bs);
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(std::signbit(xdot[i]), std::signbit(xsdot[i])) << "row " << i;
      EXPECT_EQ(xdot[i], xsdot[i]) << "row " << i;
    }
    EXPECT_EQ(A, As.topLeftCorner(n, n));
    EXPECT_EQ(B, Bs.topLeftCorner(n, 2));
  }
}

TEST(TractorTrailerModel, RejectsBadGeometry) {
  EXPECT_THROW(TractorTrailerModel(0.0, {}), std::invalid_argument);
  EXPECT_THROW(TractorTrailerModel(1.0, {{0.5, -1.0, false}}), std::invalid_argument);
  EXPECT_THROW(TractorTrailerModel(1.0, std::vector<TractorTrailerModel::Trailer>(kMaxStates)),
               std::invalid_argument);
}

TEST(TractorTrailerModel, StateLayout) {
  const TractorTrailerModel f(3.0, {{1.0, 4.0, false}, {-0.5, 3.5, true}, {0.7, 2.0, true}});
  EXPECT_EQ(f.num_states(), 9);
  EXPECT_EQ(f.num_inputs(), 4);
  EXPECT_EQ(f.trailer_steering_index(1), -1);
  EXPECT_EQ(f.trailer_steering_index(2), 7);
  EXPECT_EQ(f.trailer_steering_index(3), 8);
  EXPECT_EQ(f.trailer_steering_input(2), 2);
  EXPECT_EQ(f.trailer_steering_input(3), 3);
  const std::vector<std::string> names = f.StateNames();
  EXPECT_EQ(names[4], "trailer1_heading");
  EXPECT_EQ(names[7], "trailer2_steering");
  EXPECT_EQ(f.InputNames()[3], "trailer3_steering_rate");
  EXPECT_TRUE(f.IsPeriodic(3));
  EXPECT_TRUE(f.IsPeriodic(6));
  EXPECT_FALSE(f.IsPeriodic(2));
  EXPECT_FALSE(f.IsPeriodic(7));
}

}  // namespace
}  // namespace pathwarp
