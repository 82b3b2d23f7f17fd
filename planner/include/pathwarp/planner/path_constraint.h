// Inequality constraints c(x) <= 0 evaluated at the path points, and the
// paper's exterior penalty g(c) = (1 - exp(-c))^2 for c > 0, 0 otherwise
// (Divelbiss & Wen 1997, section III).
#ifndef PATHWARP_PLANNER_PATH_CONSTRAINT_H_
#define PATHWARP_PLANNER_PATH_CONSTRAINT_H_

#include <Eigen/Core>
#include <string>
#include <vector>

namespace pathwarp {

// g(c) and, when dg is not null, g'(c).
double ExteriorPenalty(double c, double* dg = nullptr);

// A group of scalar constraints c_r(x) <= 0, r = 0..num_rows()-1, on the
// state at one path point. Each row becomes one penalty row of the Newton
// system (summed over the path points), as in the paper.
class PathConstraint {
 public:
  virtual ~PathConstraint() = default;
  virtual int num_rows() const = 0;
  // e.g. "steering", "jackknife1", "collision"
  virtual std::string RowName(int row) const = 0;
  // Penalty weight gamma of the rows.
  virtual double weight() const = 0;
  // Back-off delta >= 0: the penalty acts on c + delta, so that its flat
  // bottom (g'(0) = 0) lands inside the feasible set, while feasibility is
  // still judged on c itself (paper-notes section 7).
  virtual double margin() const { return 0; }
  // Scale s > 0 of c: the penalty is g((c + delta) / s), so that a unit of
  // excursion means the same for lengths and angles (g saturates beyond
  // about 3, where its slope vanishes).
  virtual double penalty_scale() const { return 1; }
  // Hard rows admit no excursion at all (collision: c > 0 is overlap with
  // an obstacle); the solver's tolerance applies to the others only.
  virtual bool hard() const { return false; }
  // c (num_rows) at state x; when jacobian is true, dc_dx (num_rows x n)
  // too. c > 0 is the excursion into the infeasible region in the
  // constraint's own units (radians, scenario lengths). Allocates nothing.
  virtual void Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> c,
                        Eigen::Ref<Eigen::MatrixXd> dc_dx, bool jacobian) const = 0;
};

// |a_r . x| <= bound_r for sparse linear functionals a_r of the state:
// steering |phi| <= phi_max, jackknife |theta_{k-1} - theta_k| <= max,
// trailer wheel angle |alpha| <= max.
class StateBoundConstraint final : public PathConstraint {
 public:
  struct Row {
    std::string name;
    std::vector<std::pair<int, double>> terms;  // (state index, coefficient)
    double bound = 0;                           // > 0
  };
  StateBoundConstraint(std::vector<Row> rows, double weight, double margin = 0);

  int num_rows() const override { return static_cast<int>(rows_.size()); }
  std::string RowName(int row) const override { return rows_[row].name; }
  double weight() const override { return weight_; }
  double margin() const override { return margin_; }
  void Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> c,
                Eigen::Ref<Eigen::MatrixXd> dc_dx, bool jacobian) const override;

 private:
  std::vector<Row> rows_;
  double weight_;
  double margin_;
};

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_PATH_CONSTRAINT_H_
