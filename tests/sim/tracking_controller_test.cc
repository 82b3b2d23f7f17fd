#include "pathwarp/sim/tracking_controller.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/reference_trajectory.h"
#include "pathwarp/sim/wheel_commands.h"
#include "pathwarp/tools/plan_chain.h"

namespace pathwarp {
namespace {

// a car (no trailers) driving straight along heading `theta` at speed v (m/s)
// for N steps of h seconds: x = (x, y, phi, theta), u = (u1, u2)
ReferenceTrajectory StraightReference(double v, double theta, int N, double h) {
  ReferenceTrajectory ref;
  ref.timestep = h;
  ref.duration = N * h;
  ref.states = Eigen::MatrixXd::Zero(4, N + 1);
  ref.inputs = Eigen::MatrixXd::Zero(2, N + 1);
  for (int k = 0; k <= N; ++k) {
    ref.states(0, k) = v * k * h * std::cos(theta);
    ref.states(1, k) = v * k * h * std::sin(theta);
    ref.states(3, k) = theta;
    ref.inputs(0, k) = v;
  }
  return ref;
}

// the discretization of tracking_controller.h at reference step k
void Discretize(const TractorTrailerModel& model, const ReferenceTrajectory& ref, int k, double h,
                Eigen::MatrixXd* Ad, Eigen::MatrixXd* Bd) {
  const int n = model.num_states(), m = model.num_inputs();
  Eigen::MatrixXd A(n, n), B(n, m);
  Eigen::VectorXd xdot(n);
  model.Evaluate(ref.states.col(k), ref.inputs.col(k), xdot, &A, &B);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  *Ad = I + A * h + 0.5 * h * h * A * A;
  *Bd = (I * h + 0.5 * h * h * A) * B;
}

// the frozen-time closed loop Ad - Bd K at reference step k
Eigen::MatrixXd ClosedLoop(const TractorTrailerModel& model, const ReferenceTrajectory& ref, int k,
                           double h, const Eigen::MatrixXd& K) {
  Eigen::MatrixXd Ad, Bd;
  Discretize(model, ref, k, h, &Ad, &Bd);
  return Ad - Bd * K;
}

double SpectralRadius(const Eigen::MatrixXd& M) { return M.eigenvalues().cwiseAbs().maxCoeff(); }

// ---------------------------------------------------------------- the Riccati recursion

// Along a straight reference at heading 0 the x error is a scalar system of
// its own: row and column x of A are zero and only u1 moves x (B(x, u1) = 1),
// so e_{j+1} = e_j + h du_j with weights q = 1/position^2, r = 1/speed^2.
// Its gains come from the scalar backward recursion written out here:
//   p_N = terminal_factor q,  k_j = h p_{j+1} / (r + h^2 p_{j+1}),
//   p_j = q + p_{j+1} (1 - h k_j).
TEST(TrackingController, ScalarSubsystemMatchesTheHandRecursion) {
  const TractorTrailerModel model(2.7, {});
  const double h = 0.01;
  const int N = 50;
  const ReferenceTrajectory ref = StraightReference(1.0, 0.0, N, h);
  LqrWeights w;
  w.position = 0.01;
  w.speed = 0.1;
  w.terminal_factor = 4;
  const TrackingController lqr(model, ref, 1, w);
  ASSERT_EQ(lqr.num_control_steps(), N);

  const double q = 1 / (w.position * w.position), r = 1 / (w.speed * w.speed);
  double p = w.terminal_factor * q;
  for (int j = N - 1; j >= 0; --j) {
    const double k = h * p / (r + h * h * p);
    const Eigen::MatrixXd& K = lqr.gain(j);
    ASSERT_EQ(K.rows(), 2);
    ASSERT_EQ(K.cols(), 4);
    EXPECT_NEAR(K(0, 0), k, 1e-9 * k) << "step " << j;
    // decoupled: u1 sees only x, x moves only u1
    EXPECT_NEAR(K(0, 1), 0, 1e-12) << "step " << j;
    EXPECT_NEAR(K(0, 2), 0, 1e-12) << "step " << j;
    EXPECT_NEAR(K(0, 3), 0, 1e-12) << "step " << j;
    EXPECT_NEAR(K(1, 0), 0, 1e-12) << "step " << j;
    p = q + p * (1 - h * k);
  }
  // hand numbers for the last step: p_N = 4e4, k = 0.01 * 4e4 / (100 + 4) = 3.846...
  EXPECT_NEAR(lqr.gain(N - 1)(0, 0), 400.0 / 104.0, 1e-12);
}

// At rest (u = 0) A = 0 and B = f(x): one control step gives the one-step
// gains K = (R + Bd' P Bd)^-1 Bd' P Ad with Ad = I, Bd = h B, P = terminal Q;
// at heading 0 and steering 0, u1 drives x and u2 drives the steering.
TEST(TrackingController, OneStepAtRestIsTheHandSolution) {
  const TractorTrailerModel model(2.0, {});
  const double h = 0.02;
  ReferenceTrajectory ref = StraightReference(0.0, 0.0, 1, h);
  const LqrWeights w;  // defaults
  const TrackingController lqr(model, ref, 1, w);
  ASSERT_EQ(lqr.num_control_steps(), 1);
  const double qx = w.terminal_factor / (w.position * w.position);
  const double qphi = w.terminal_factor / (w.steering * w.steering);
  const double r1 = 1 / (w.speed * w.speed), r2 = 1 / (w.steering_rate * w.steering_rate);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(2, 4);
  expected(0, 0) = h * qx / (r1 + h * h * qx);
  expected(1, 2) = h * qphi / (r2 + h * h * qphi);
  EXPECT_LT((lqr.gain(0) - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff())
      << lqr.gain(0);
}

TEST(TrackingController, GainShapesFollowTheControlPeriod) {
  const TractorTrailerModel model(26.5 * 0.0254, {{12.25 * 0.0254, 39 * 0.0254, true}});
  const int n = model.num_states(), m = model.num_inputs();
  ReferenceTrajectory ref;
  ref.timestep = 0.002;
  ref.states = Eigen::MatrixXd::Zero(n, 101);
  ref.inputs = Eigen::MatrixXd::Zero(m, 101);
  ref.inputs.row(0).setConstant(0.3);
  ref.duration = 100 * ref.timestep;
  const TrackingController lqr(model, ref, 7);
  EXPECT_EQ(lqr.steps_per_control(), 7);
  EXPECT_EQ(lqr.num_control_steps(), 15);  // ceil(100 / 7)
  for (int j = 0; j < lqr.num_control_steps(); ++j) {
    EXPECT_EQ(lqr.gain(j).rows(), m);
    EXPECT_EQ(lqr.gain(j).cols(), n);
    EXPECT_TRUE(lqr.gain(j).allFinite());
  }
}

// ---------------------------------------------------------------- stability

// tt-dock-collision planned, and the reference the replay builds from the
// plan (SI units, the scenario's 2 ms step)
struct Docking {
  Docking()
      : plan(PlanScenarioFile(
            std::string(PATHWARP_SOURCE_DIR) + "/scenarios/tt-dock-collision.yaml", &scenario)),
        layout(MakeVehicleLayout(scenario)),
        map(layout),
        ref(MakeReferenceTrajectory(map, StateToSi(scenario.start, layout.meters_per_unit),
                                    CoefficientsToSi(plan.coefficients, layout.meters_per_unit),
                                    scenario.simulation.max_speed, scenario.simulation.timestep)) {}
  Scenario scenario;  // first: planning fills it
  Plan plan;
  VehicleLayout layout;
  WheelCommandMap map;
  ReferenceTrajectory ref;
};

// Along the planned docking (tt-dock-collision, with the reference the replay
// builds) the feedback shrinks the error dynamics. The gains are time varying,
// so the test looks at the state transition over 1 s windows,
// Phi = prod_j (Ad_j - Bd_j K_j), against the open loop's (K = 0):
// - driving forward the open loop is marginal (radius 1: a position or
//   heading error stays) and the closed loop contracts (measured 0.84-0.99);
// - reversing, the trailer's jackknife mode grows in the open loop (1.04-1.54
//   per second) and the feedback at least halves its growth rate (measured
//   closed loop 1.004-1.19: the transition's radius is no stability measure
//   for a time-varying loop; the cost to go is, and it contracts in every
//   window: CostToGoContractsAlongTheDocking below).
// The frozen-time radius of one step (A = 0 and a rank-2 B at rest) is no
// criterion for a time-varying loop: it is printed, not asserted.
TEST(TrackingController, ClosedLoopShrinksTheErrorsAlongTheDocking) {
  const Docking d;
  ASSERT_EQ(d.plan.summary.status, SolverStatus::kConverged) << d.plan.summary.message;
  const WheelCommandMap& map = d.map;
  const ReferenceTrajectory& ref = d.ref;
  const double dt = d.scenario.simulation.timestep;
  const int spc = 5;  // the replay's 10 ms control period at a 2 ms step
  const TrackingController lqr(map.model(), ref, spc);
  const int n = map.model().num_states();
  const double peak = ref.inputs.row(0).cwiseAbs().maxCoeff();
  ASSERT_GT(peak, 0);
  const int window = static_cast<int>(std::lround(1.0 / (spc * dt)));  // 1 s
  const int J = lqr.num_control_steps();
  ASSERT_GT(J, 3 * window);
  double worst_forward = 0, worst_reverse_ratio = 0, worst_frozen = 0;
  int forward = 0, reverse = 0;
  for (int j0 = 0; j0 + window <= J; j0 += window) {
    Eigen::MatrixXd closed = Eigen::MatrixXd::Identity(n, n), open = closed;
    double slowest = 1e300, mean_speed = 0;
    for (int j = j0; j < j0 + window; ++j) {
      const int k = std::min(j * spc, ref.num_steps());
      slowest = std::min(slowest, std::abs(ref.inputs(0, k)));
      mean_speed += ref.inputs(0, k) / window;
      const Eigen::MatrixXd Acl = ClosedLoop(map.model(), ref, k, spc * dt, lqr.gain(j));
      closed = Acl * closed;
      open = ClosedLoop(map.model(), ref, k, spc * dt, Eigen::MatrixXd::Zero(2, n)) * open;
      worst_frozen = std::max(worst_frozen, SpectralRadius(Acl));
    }
    // windows where the vehicle stops (a change of direction) are skipped
    if (slowest < 0.05 * peak) continue;
    const double rho_closed = SpectralRadius(closed), rho_open = SpectralRadius(open);
    if (mean_speed > 0) {
      ++forward;
      worst_forward = std::max(worst_forward, rho_closed);
      EXPECT_NEAR(rho_open, 1.0, 1e-6) << "window from control step " << j0;
      EXPECT_LT(rho_closed, 0.995) << "window from control step " << j0;
    } else {
      ++reverse;
      ASSERT_GT(rho_open, 1.0) << "window from control step " << j0;
      const double ratio = std::log(rho_closed) / std::log(rho_open);
      worst_reverse_ratio = std::max(worst_reverse_ratio, ratio);
      EXPECT_LT(ratio, 0.5) << "window from control step " << j0 << ": closed " << rho_closed
                            << ", open " << rho_open;
    }
  }
  std::printf(
      "tt-dock-collision, 1 s windows of %d control steps: %d forward (closed-loop "
      "transition radius at most %.4f), %d reversing (growth rate at most %.3f of the "
      "open loop's); frozen-time radius of one step at most %.6f\n",
      J, forward, worst_forward, reverse, worst_reverse_ratio, worst_frozen);
  EXPECT_GE(forward, 3);
  EXPECT_GE(reverse, 3);
}

// The stability statement for a time-varying loop: the optimal cost to go
// V_j(e) = e' P_j e (P_j from the backward Riccati recursion, written out here
// from the weights and the discretization of tracking_controller.h) is a
// Lyapunov function of the closed loop with the controller's gains:
//   V_{j+1}((Ad_j - Bd_j K_j) e) <= V_j(e) - e' Q e   at every control step,
// because P_j = Q + K' R K + Acl' P_{j+1} Acl for the Riccati gain K. With Q > 0 and the P_j
// bounded, the errors along the plan stay bounded and go to zero. Over each
// 1 s window the cost to go therefore contracts,
//   c = max_e V_{j0+w}(Phi e) / V_{j0}(e) < 1,   Phi = prod_j (Ad_j - Bd_j K_j),
// forward, reversing and through the cusps alike. The spectral radius of Phi
// itself exceeds 1 in some reversing windows (the test above): P shrinks along
// them (less of the horizon is left), so an error may grow in the Euclidean
// norm while its cost to go falls. Gains that are not the Riccati gains (too
// weak or too strong) break the inequality.
TEST(TrackingController, CostToGoContractsAlongTheDocking) {
  const Docking d;
  ASSERT_EQ(d.plan.summary.status, SolverStatus::kConverged) << d.plan.summary.message;
  const WheelCommandMap& map = d.map;
  const ReferenceTrajectory& ref = d.ref;
  const double dt = d.scenario.simulation.timestep;
  const int spc = 5;  // the replay's 10 ms control period at a 2 ms step
  const LqrWeights weights;
  const TrackingController lqr(map.model(), ref, spc, weights);
  const TractorTrailerModel& model = map.model();
  const int n = model.num_states(), J = lqr.num_control_steps();
  const double h = spc * dt;

  // Q and the cost to go P_j, j = 0..J, by the recursion of the header
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) {
    const double scale = i < 2 ? weights.position
                         : i == TractorTrailerModel::kSteering || !model.IsPeriodic(i)
                             ? weights.steering
                             : weights.heading;
    q[i] = 1 / (scale * scale);
  }
  const Eigen::MatrixXd Q = q.asDiagonal();
  Eigen::VectorXd r(model.num_inputs());
  r[0] = 1 / (weights.speed * weights.speed);
  for (int i = 1; i < r.size(); ++i) r[i] = 1 / (weights.steering_rate * weights.steering_rate);
  const Eigen::MatrixXd R = r.asDiagonal();
  std::vector<Eigen::MatrixXd> P(J + 1), Acl(J);
  P[J] = weights.terminal_factor * Q;
  Eigen::MatrixXd Ad, Bd;
  for (int j = J - 1; j >= 0; --j) {
    const int k = std::min(j * spc, ref.num_steps());
    Discretize(model, ref, k, h, &Ad, &Bd);
    Acl[j] = Ad - Bd * lqr.gain(j);
    const Eigen::MatrixXd BtP = Bd.transpose() * P[j + 1];
    const Eigen::MatrixXd S = R + BtP * Bd;
    P[j] = Q + Ad.transpose() * P[j + 1] * Ad - (BtP * Ad).transpose() * S.ldlt().solve(BtP * Ad);
    P[j] = 0.5 * (P[j] + P[j].transpose()).eval();
  }

  // every step: P_j - Q - Acl' P_{j+1} Acl >= 0; it is K' R K for the Riccati
  // gain, K' R K - (K - K*)' S (K - K*) for another
  double worst_step = 0, p_max = 0;
  for (int j = 0; j < J; ++j) {
    const Eigen::MatrixXd decrease = P[j] - Q - Acl[j].transpose() * P[j + 1] * Acl[j];
    const double scale = P[j].diagonal().maxCoeff();
    p_max = std::max(p_max, scale);
    const double lowest =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(decrease).eigenvalues().minCoeff();
    worst_step = std::min(worst_step, lowest / scale);
  }
  EXPECT_GT(worst_step, -1e-9) << "the cost to go grows at some control step";

  // every 1 s window, stopped ones included
  const int window = static_cast<int>(std::lround(1.0 / h));
  double worst_window = 0;
  int windows = 0;
  for (int j0 = 0; j0 + window <= J; j0 += window) {
    Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(n, n);
    for (int j = j0; j < j0 + window; ++j) Phi = Acl[j] * Phi;
    // c = largest eigenvalue of L^-1 Phi' P_end Phi L^-T with P_j0 = L L'
    const Eigen::LLT<Eigen::MatrixXd> llt(P[j0]);
    ASSERT_EQ(llt.info(), Eigen::Success) << "window from control step " << j0;
    const Eigen::MatrixXd Linv_Phit = llt.matrixL().solve(Phi.transpose());  // L^-1 Phi'
    const Eigen::MatrixXd M = Linv_Phit * P[j0 + window] * Linv_Phit.transpose();
    const double c = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (M + M.transpose()))
                         .eigenvalues()
                         .maxCoeff();
    EXPECT_LT(c, 1.0) << "window from control step " << j0;
    worst_window = std::max(worst_window, c);
    ++windows;
  }
  std::printf(
      "tt-dock-collision, %d windows of 1 s: the cost to go falls to at most %.4f of itself per "
      "window (largest P entry %.3g); per step, P_j - Q - Acl' P Acl has its lowest eigenvalue "
      "at %.2g of P's scale\n",
      windows, worst_window, p_max, worst_step);
  EXPECT_GE(windows, 50);
}

// ---------------------------------------------------------------- errors and feedback

// A reference heading that runs past +180 deg (the planner's headings are
// continuous) against a measured heading from atan2 in (-180, 180]: the
// error is the small angle between them, not 360 deg minus it.
TEST(TrackingController, HeadingErrorWrapsAcrossPlusMinus180) {
  const TractorTrailerModel model(26.5 * 0.0254, {{12.25 * 0.0254, 39 * 0.0254, false}});
  const double h = 0.01;
  const int N = 40;
  ReferenceTrajectory ref;
  ref.timestep = h;
  ref.duration = N * h;
  ref.states = Eigen::MatrixXd::Zero(5, N + 1);
  ref.inputs = Eigen::MatrixXd::Zero(2, N + 1);
  for (int k = 0; k <= N; ++k) {
    // tractor and trailer headings sweep from 170 to 190 deg
    ref.states(3, k) = ref.states(4, k) = (170 + 20.0 * k / N) * kPi / 180;
    ref.inputs(0, k) = 0.5;
  }
  const TrackingController lqr(model, ref, 1);
  const int k = N;  // reference at 190 deg
  Eigen::VectorXd x = ref.states.col(k);
  x[3] = -169 * kPi / 180;  // tractor measured at 191 deg
  x[4] = -171 * kPi / 180;  // trailer measured at 189 deg
  Eigen::VectorXd e, du;
  lqr.Feedback(k, x, &e, &du);
  EXPECT_NEAR(e[3], 1 * kPi / 180, 1e-12);
  EXPECT_NEAR(e[4], -1 * kPi / 180, 1e-12);
  // the same feedback as for the unwrapped measurement
  Eigen::VectorXd x_continuous = x, e2, du2;
  x_continuous[3] = 191 * kPi / 180;
  x_continuous[4] = 189 * kPi / 180;
  lqr.Feedback(k, x_continuous, &e2, &du2);
  EXPECT_LT((du - du2).cwiseAbs().maxCoeff(), 1e-9 * (1 + du2.cwiseAbs().maxCoeff()));
  EXPECT_LT(du.cwiseAbs().maxCoeff(), 1e3) << du.transpose();
  // and halfway (180 deg) from both sides
  x = ref.states.col(N / 2);
  x[3] = -179.5 * kPi / 180;
  lqr.Error(N / 2, x, &e);
  EXPECT_NEAR(e[3], 0.5 * kPi / 180, 1e-12);
  // positions and the steering angle are not periodic: never wrapped
  x = ref.states.col(0);
  x[0] += 7.0;
  x[2] += 4.0;
  lqr.Error(0, x, &e);
  EXPECT_NEAR(e[0], 7.0, 1e-12);
  EXPECT_NEAR(e[2], 4.0, 1e-12);
}

// reference steps outside [0, N] use the first or last reference state and gain
TEST(TrackingController, StepsOutsideTheReferenceAreClamped) {
  const TractorTrailerModel model(2.7, {});
  const double h = 0.01;
  const int N = 30;
  const ReferenceTrajectory ref = StraightReference(1.0, 0.3, N, h);
  const TrackingController lqr(model, ref, 4);
  ASSERT_EQ(lqr.num_control_steps(), 8);  // ceil(30 / 4)
  Eigen::VectorXd x(4);
  x << 0.05, -0.02, 0.01, 0.32;
  Eigen::VectorXd e_before, du_before, e_first, du_first;
  lqr.Feedback(-10, x, &e_before, &du_before);
  lqr.Feedback(0, x, &e_first, &du_first);
  EXPECT_EQ(e_before, e_first);
  EXPECT_EQ(du_before, du_first);
  EXPECT_LT((du_first + lqr.gain(0) * e_first).cwiseAbs().maxCoeff(), 1e-12);

  Eigen::VectorXd xl = ref.states.col(N);
  xl[1] += 0.01;
  Eigen::VectorXd e_after, du_after, e_last, du_last;
  lqr.Feedback(N + 500, xl, &e_after, &du_after);
  lqr.Feedback(N, xl, &e_last, &du_last);
  EXPECT_EQ(e_after, e_last);
  EXPECT_EQ(du_after, du_last);
  EXPECT_NEAR(e_last[1], 0.01, 1e-12);
  // step N belongs to no control step of its own: the last gain applies
  EXPECT_LT((du_last + lqr.gain(lqr.num_control_steps() - 1) * e_last).cwiseAbs().maxCoeff(),
            1e-12);
  // inside, step k uses gain k / steps_per_control
  Eigen::VectorXd e, du;
  lqr.Feedback(13, x, &e, &du);
  EXPECT_LT((du + lqr.gain(3) * e).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(TrackingController, InvalidWeightsAndSizesAreRejected) {
  const TractorTrailerModel model(2.7, {});
  const ReferenceTrajectory ref = StraightReference(1.0, 0.0, 10, 0.01);
  EXPECT_TRUE(LqrWeights().IsValid());
  const double bad[] = {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity()};
  double LqrWeights::*fields[] = {&LqrWeights::position,      &LqrWeights::steering,
                                  &LqrWeights::heading,       &LqrWeights::speed,
                                  &LqrWeights::steering_rate, &LqrWeights::terminal_factor};
  const char* names[] = {"position", "steering",      "heading",
                         "speed",    "steering_rate", "terminal_factor"};
  for (int f = 0; f < 6; ++f) {
    for (double value : bad) {
      LqrWeights w;
      w.*fields[f] = value;
      std::string error;
      EXPECT_FALSE(w.IsValid(&error)) << names[f] << " = " << value;
      EXPECT_EQ(error.rfind(names[f], 0), 0u) << error;
      try {
        TrackingController lqr(model, ref, 1, w);
        ADD_FAILURE() << "no exception for " << names[f] << " = " << value;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(names[f]), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_THROW(TrackingController(model, ref, 0), std::invalid_argument);
  // a reference of another model (a trailer's heading more)
  const TractorTrailerModel with_trailer(2.7, {{0.5, 3.0, false}});
  EXPECT_THROW(TrackingController(with_trailer, ref, 1), std::invalid_argument);
  ReferenceTrajectory empty = ref;
  empty.states.resize(4, 1);
  empty.inputs.resize(2, 1);
  EXPECT_THROW(TrackingController(model, empty, 1), std::invalid_argument);
}

}  // namespace
}  // namespace pathwarp
