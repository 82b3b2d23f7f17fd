#include "pathwarp/planner/path_integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "pathwarp/planner/jacobian_checker.h"
#include "pathwarp/planner/plan_scenario.h"
#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

Eigen::VectorXd RandomCoefficients(const PathIntegrator& in, double speed, double rate) {
  std::srand(11);
  const int M = in.basis().size();
  Eigen::VectorXd lambda = Eigen::VectorXd::Random(in.num_parameters());
  lambda.head(M) *= speed;
  lambda.tail(in.num_parameters() - M) *= rate;
  // decay with the harmonic so that the path is smooth
  for (int i = 0; i < in.num_inputs(); ++i) {
    for (int k = 1; 2 * k < M; ++k) lambda.segment(i * M + 2 * k - 1, 2) /= k;
  }
  return lambda;
}

// dx(t_j)/dlambda from the forward sensitivities equals central differences
// of the whole map lambda -> x(t_j), at several path points.
TEST(PathIntegrator, SensitivityMatchesFiniteDifferencesOfThePath) {
  const TractorTrailerModel model(26.5, {{12.25, 39, false}, {-5.0, 30, true}});
  const PathIntegrator in(model, 6, 21, 2);
  PathData d = in.CreateData();
  const Eigen::VectorXd lambda = RandomCoefficients(in, 60, 1.0);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(model.num_states());
  x0[2] = 0.1;
  in.IntegrateWithSensitivity(x0, lambda, &d);
  for (int j : {5, 13, 20}) {
    auto fn = [&](const Eigen::VectorXd& lam) {
      PathData e = in.CreateData();
      in.Integrate(x0, lam, &e);
      return Eigen::VectorXd(e.states.col(j));
    };
    JacobianCheckOptions opt;
    opt.tolerance = 1e-6;
    const JacobianCheckResult r = CheckJacobian(fn, lambda, d.sensitivity[j], opt);
    EXPECT_TRUE(r.ok) << "path point " << j << ": " << r.message;
  }
  // and states agree between the two integrations
  PathData e = in.CreateData();
  in.Integrate(x0, lambda, &e);
  EXPECT_EQ((e.states - d.states).cwiseAbs().maxCoeff(), 0.0);
}

// The integration at the planner's settings against a much finer one, on a
// converged docking plan: far below the planner's tolerance of 0.01.
TEST(PathIntegrator, AccurateAgainstAFineReference) {
  const Scenario s = testing::PaperDockFree();
  const Plan plan = PlanScenario(s);
  const TractorTrailerModel model(s.vehicle);
  const int M = static_cast<int>(plan.coefficients.cols());
  Eigen::VectorXd lambda(2 * M);
  lambda << plan.coefficients.row(0).transpose(), plan.coefficients.row(1).transpose();
  const PathIntegrator fine(model, s.planner.harmonics, s.planner.path_points, 256);
  PathData ref = fine.CreateData();
  fine.Integrate(s.start, lambda, &ref);
  const double err = (plan.states.transpose() - ref.states).cwiseAbs().maxCoeff();
  EXPECT_LT(err, 1e-3) << "max deviation from the 256-substep reference";
}

TEST(PathIntegrator, InputsAtPathPointsFollowTheBasis) {
  const UnicycleModel model;
  const PathIntegrator in(model, 3, 11, 1);
  PathData d = in.CreateData();
  const Eigen::VectorXd lambda = RandomCoefficients(in, 1, 1);
  in.Integrate(Eigen::Vector3d::Zero(), lambda, &d);
  Eigen::VectorXd phi(in.basis().size()), u(2);
  for (int j = 0; j < in.path_points(); ++j) {
    in.Inputs(lambda, in.path_time(j), phi, u);
    EXPECT_NEAR((d.inputs.col(j) - u).norm(), 0, 1e-12);
  }
}

TEST(PathIntegrator, UnicycleStraightLineIsExact) {
  const UnicycleModel model;
  const PathIntegrator in(model, 2, 11, 1);
  PathData d = in.CreateData();
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(in.num_parameters());
  lambda[0] = 2.0;  // constant speed 2, no turning
  in.Integrate(Eigen::Vector3d(1, 1, M_PI / 2), lambda, &d);
  EXPECT_NEAR(d.states(0, 10), 1.0, 1e-12);
  EXPECT_NEAR(d.states(1, 10), 3.0, 1e-12);
}

// The basis tables are shared between integrators of the same harmonics and
// node count (however the nodes split into path points and substeps), hold
// exactly FourierBasis::Evaluate's numbers, and integrators on a shared
// table integrate exactly as before; the cache stays within its budget,
// and an evicted table lives on in the integrators that hold it.
TEST(BasisTable, SharedExactAndBounded) {
  const FourierBasis basis(7);
  const auto a = BasisTable(basis, 201);
  const auto b = BasisTable(basis, 201);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(BasisTable(FourierBasis(6), 201).get(), a.get());
  ASSERT_EQ(a->rows(), basis.size());
  ASSERT_EQ(a->cols(), 201);
  Eigen::VectorXd phi(basis.size());
  for (int i = 0; i < 201; ++i) {
    basis.Evaluate(static_cast<double>(i) / 200, phi);
    ASSERT_TRUE((a->col(i).array() == phi.array()).all()) << "node " << i;
  }
  EXPECT_THROW(BasisTable(basis, 1), std::invalid_argument);

  // 101 points x 2 substeps and 201 points x 1: the same 401 nodes
  const UnicycleModel model;
  const PathIntegrator coarse(model, 7, 101, 2), fine(model, 7, 201, 1);
  Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(coarse.num_parameters(), -1, 1);
  PathData dc = coarse.CreateData(false), df = fine.CreateData(false);
  coarse.Integrate(Eigen::Vector3d(0, 0, 0), lambda, &dc);
  fine.Integrate(Eigen::Vector3d(0, 0, 0), lambda, &df);
  for (int j = 0; j < 101; ++j)
    EXPECT_TRUE((dc.states.col(j).array() == df.states.col(2 * j).array()).all()) << j;

  // tables of 8 MB (500 harmonics, 1001 nodes) until the budget evicts the
  // first one: it is then made anew, while a holder keeps the old one
  const FourierBasis big(500);
  const size_t table_bytes = sizeof(double) * big.size() * 1001;
  const auto first = BasisTable(big, 1001);
  const int fill = static_cast<int>(kBasisTableCacheBytes / table_bytes) + 1;
  for (int k = 1; k <= fill; ++k) BasisTable(big, 1001 + k);
  const auto again = BasisTable(big, 1001);
  EXPECT_NE(again.get(), first.get()) << "evicted and made anew";
  EXPECT_TRUE((again->array() == first->array()).all());
}

}  // namespace
}  // namespace pathwarp
