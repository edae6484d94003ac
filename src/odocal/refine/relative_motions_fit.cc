#include "odocal/refine/relative_motions_fit.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "Eigen/Dense"
#include "glog/logging.h"
#include "odocal/core/normalize_angle.h"

namespace odocal::internal {
namespace {

// Noise stds are floored here (m, rad) so that noise-free data whiten to
// finite weights.
constexpr double kMinNoiseStd = 1e-12;
// The information of the free parameters is singular when its
// equilibrated reciprocal condition number is below this.
constexpr double kMinReciprocalCondition = 1e-12;
// The median of |N(0, s^2)| is 0.6745 s; of the norm of two such, s
// sqrt(2 ln 2) = 1.1774 s.
constexpr double kMedianAbsPerStd = 0.674490;
constexpr double kMedianNormPerStd = 1.177410;

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  return values[mid];
}

}  // namespace

bool InformationInvertible(const Eigen::MatrixXd& information) {
  if (information.rows() == 0) return true;
  const Eigen::VectorXd d = information.diagonal();
  if ((d.array() <= 0.0).any()) return false;
  const Eigen::VectorXd s = d.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled = s.asDiagonal() * information * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled);
  const Eigen::VectorXd values = eig.eigenvalues();
  return values(0) > kMinReciprocalCondition * values(values.size() - 1);
}

MotionFit::MotionFit(const RobotParams& robot, bool yaw_only)
    : robot_(robot), yaw_only_(yaw_only) {
  params = {1.0, 1.0, 1.0, 0.0, 0.0, 0.0};
  held.fill(false);
}

void MotionFit::BuildCostFunctions() {
  costs_.clear();
  costs_.reserve(motions.size());
  for (const RelativeMotion* m : motions) {
    costs_.emplace_back(
        yaw_only_ ? GyroYawResidual::Create(robot_, *m, &weights_)
                  : RelativeMotionResidual::Create(robot_, *m, &weights_));
  }
  inlier_.assign(motions.size(), 1);
}

int MotionFit::NumFree() const {
  int free = 0;
  for (int i = 0; i < NumParams(); ++i) free += held[i] ? 0 : 1;
  return free;
}

void MotionFit::Evaluate(size_t i, double* residual, double* jacobian) const {
  const double* blocks[2] = {params.data(), params.data() + kNumErrorParams};
  const int rows = NumRows();
  const int second = NumParams() - kNumErrorParams;
  double j0[3 * kNumErrorParams];
  double j1[3 * kNumMountParams];
  double* jacobians[2] = {j0, j1};
  costs_[i]->Evaluate(blocks, residual, jacobian ? jacobians : nullptr);
  if (jacobian == nullptr) return;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < kNumErrorParams; ++c) {
      jacobian[r * NumParams() + c] = j0[r * kNumErrorParams + c];
    }
    for (int c = 0; c < second; ++c) {
      jacobian[r * NumParams() + kNumErrorParams + c] = j1[r * second + c];
    }
  }
}

void MotionFit::Unwhitened(size_t i, double* residual) const {
  Evaluate(i, residual, nullptr);
  if (yaw_only_) {
    residual[0] /= weights_.yaw_per_rad;
    return;
  }
  residual[0] /= weights_.position_per_m;
  residual[1] /= weights_.position_per_m;
  residual[2] /= weights_.yaw_per_rad;
}

double MotionFit::PositionCost() const {
  double cost = 0.0;
  double r[3];
  for (size_t i = 0; i < motions.size(); ++i) {
    Unwhitened(i, r);
    cost += r[0] * r[0] + r[1] * r[1];
  }
  return cost;
}

double MotionFit::Cost() const {
  double cost = 0.0;
  double r[3];
  for (size_t i = 0; i < motions.size(); ++i) {
    if (!inlier_[i]) continue;
    Evaluate(i, r, nullptr);
    for (int k = 0; k < NumRows(); ++k) cost += 0.5 * r[k] * r[k];
  }
  return cost;
}

void MotionFit::SetRobustNoise() {
  std::vector<double> norms, yaws;
  double r[3];
  for (size_t i = 0; i < motions.size(); ++i) {
    if (!inlier_[i]) continue;
    Unwhitened(i, r);
    if (yaw_only_) {
      yaws.push_back(std::abs(r[0]));
    } else {
      norms.push_back(std::hypot(r[0], r[1]));
      yaws.push_back(std::abs(r[2]));
    }
  }
  const double yaw_std = Median(yaws) / kMedianAbsPerStd;
  weights_.yaw_per_rad = 1.0 / std::max(kMinNoiseStd, yaw_std);
  if (!yaw_only_) {
    const double position_std = Median(norms) / kMedianNormPerStd;
    weights_.position_per_m = 1.0 / std::max(kMinNoiseStd, position_std);
  }
}

void MotionFit::SetInlierNoise() {
  double sum_position = 0.0, sum_yaw = 0.0;
  int n = 0;
  double r[3];
  for (size_t i = 0; i < motions.size(); ++i) {
    if (!inlier_[i]) continue;
    Unwhitened(i, r);
    ++n;
    if (yaw_only_) {
      sum_yaw += r[0] * r[0];
    } else {
      sum_position += r[0] * r[0] + r[1] * r[1];
      sum_yaw += r[2] * r[2];
    }
  }
  // The free parameters take their share of the degrees of freedom from
  // both groups alike.
  const double rows = double(n) * NumRows();
  const double dof_factor = rows / std::max(1.0, rows - NumFree());
  weights_.yaw_per_rad =
      1.0 / std::max(kMinNoiseStd, std::sqrt(sum_yaw / n * dof_factor));
  if (!yaw_only_) {
    weights_.position_per_m =
        1.0 / std::max(kMinNoiseStd,
                       std::sqrt(sum_position / (2.0 * n) * dof_factor));
  }
}

int MotionFit::Trim() {
  std::vector<std::pair<double, size_t>> position, yaw;
  double r[3];
  int n = 0;
  for (size_t i = 0; i < motions.size(); ++i) {
    if (!inlier_[i]) continue;
    ++n;
    Evaluate(i, r, nullptr);
    const double e_yaw = yaw_only_ ? r[0] * r[0] : r[2] * r[2];
    if (e_yaw > kTrimChiSquareYaw) yaw.emplace_back(e_yaw, i);
    if (!yaw_only_) {
      const double e_position = r[0] * r[0] + r[1] * r[1];
      if (e_position > kTrimChiSquarePosition) {
        position.emplace_back(e_position, i);
      }
    }
  }
  const size_t cap = std::max<size_t>(1, size_t(kTrimFraction * n));
  int dropped = 0;
  for (auto* group : {&position, &yaw}) {
    std::sort(group->rbegin(), group->rend());
    for (size_t k = 0; k < group->size() && k < cap; ++k) {
      const size_t i = (*group)[k].second;
      if (inlier_[i]) {
        inlier_[i] = 0;
        ++dropped;
      }
    }
  }
  return dropped;
}

bool MotionFit::Solve(const RefinementOptions& options, std::string* error) {
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  double* errors = params.data();
  double* second = params.data() + kNumErrorParams;
  ceres::LossFunction* loss = nullptr;
  const double scale = options.loss_scale_m > 0.0
                           ? options.loss_scale_m * weights_.position_per_m
                           : (options.loss == LossType::kHuber ? 1.345 : 2.385);
  if (options.loss == LossType::kHuber) loss = new ceres::HuberLoss(scale);
  if (options.loss == LossType::kCauchy) loss = new ceres::CauchyLoss(scale);
  // The problem owns 'loss' and deletes it once however many blocks use it.
  int blocks = 0;
  for (size_t i = 0; i < motions.size(); ++i) {
    if (!inlier_[i]) continue;
    problem.AddResidualBlock(costs_[i].get(), loss, errors, second);
    ++blocks;
  }
  if (blocks == 0) {
    delete loss;
    *error = "relative motions: no interval left to fit";
    return false;
  }
  const int second_size = NumParams() - kNumErrorParams;
  auto hold = [&](double* block, int offset, int size) {
    std::vector<int> constant;
    for (int k = 0; k < size; ++k) {
      if (held[offset + k]) constant.push_back(k);
    }
    if (int(constant.size()) == size) {
      problem.SetParameterBlockConstant(block);
    } else if (!constant.empty()) {
      problem.SetManifold(block, new ceres::SubsetManifold(size, constant));
    }
  };
  hold(errors, 0, kNumErrorParams);
  hold(second, kNumErrorParams, second_size);
  const ParameterBox& box = options.box;
  const double lo[3] = {box.e_b_min, box.e_d_min, box.e_s_min};
  const double hi[3] = {box.e_b_max, box.e_d_max, box.e_s_max};
  for (int k = 0; k < kNumErrorParams; ++k) {
    if (held[k]) continue;
    problem.SetParameterLowerBound(errors, k, lo[k]);
    problem.SetParameterUpperBound(errors, k, hi[k]);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  // Tight: the mounting-yaw metamorphic test compares fits to 1e-9.
  solver.function_tolerance = 1e-15;
  solver.gradient_tolerance = 1e-15;
  solver.parameter_tolerance = 1e-13;
  solver.num_threads = 1;
  solver.logging_type =
      options.verbosity >= 1 ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  if (options.verbosity >= 2) VLOG(1) << summary.FullReport();
  termination_ = summary.termination_type;
  message_ = summary.message;
  iterations_ = int(summary.iterations.size());
  return true;
}

void MotionFit::NormalEquations(Eigen::MatrixXd* information,
                                Eigen::VectorXd* gradient) const {
  const int np = NumParams();
  *information = Eigen::MatrixXd::Zero(np, np);
  if (gradient != nullptr) *gradient = Eigen::VectorXd::Zero(np);
  double r[3];
  double j[3 * kNumFitParams];
  for (size_t i = 0; i < motions.size(); ++i) {
    if (!inlier_[i]) continue;
    Evaluate(i, r, j);
    const Eigen::Map<
        const Eigen::
            Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
        jac(j, NumRows(), np);
    information->noalias() += jac.transpose() * jac;
    if (gradient != nullptr) {
      gradient->noalias() +=
          jac.transpose() * Eigen::Map<const Eigen::VectorXd>(r, NumRows());
    }
  }
}

Eigen::MatrixXd MotionFit::Information() const {
  Eigen::MatrixXd information;
  NormalEquations(&information, nullptr);
  return information;
}

void MotionFit::GaussNewtonStep(const ParameterBox& box) {
  Eigen::MatrixXd information;
  Eigen::VectorXd gradient;
  NormalEquations(&information, &gradient);
  std::vector<int> free;
  for (int i = 0; i < NumParams(); ++i) {
    if (!held[i]) free.push_back(i);
  }
  const int n = int(free.size());
  Eigen::MatrixXd h(n, n);
  Eigen::VectorXd g(n);
  for (int a = 0; a < n; ++a) {
    g(a) = gradient(free[a]);
    for (int b = 0; b < n; ++b) h(a, b) = information(free[a], free[b]);
  }
  if (n == 0 || !InformationInvertible(h)) return;
  const Eigen::VectorXd step = -h.ldlt().solve(g);
  for (int a = 0; a < n; ++a) params[free[a]] += step(a);
  params[kFitEb] = std::clamp(params[kFitEb], box.e_b_min, box.e_b_max);
  params[kFitEd] = std::clamp(params[kFitEd], box.e_d_min, box.e_d_max);
  params[kFitEs] = std::clamp(params[kFitEs], box.e_s_min, box.e_s_max);
}

}  // namespace odocal::internal
