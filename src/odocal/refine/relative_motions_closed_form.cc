#include "odocal/refine/relative_motions_closed_form.h"

#include <cmath>

#include "Eigen/Dense"
#include "odocal/core/diff_drive_kinematics.h"

namespace odocal::internal {
namespace {

// A normal matrix whose column-equilibrated reciprocal condition number is
// below this is singular: the data do not separate its unknowns (far above
// the ~1e-16 of rounding, far below any design that observes them).
constexpr double kMinReciprocalCondition = 1e-9;

bool WellConditioned(const Eigen::MatrixXd& normal) {
  const Eigen::VectorXd d = normal.diagonal().cwiseSqrt();
  if ((d.array() <= 0.0).any()) return false;
  const Eigen::MatrixXd scaled =
      d.cwiseInverse().asDiagonal() * normal * d.cwiseInverse().asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled);
  const Eigen::VectorXd values = eig.eigenvalues();
  return values(0) > kMinReciprocalCondition * values(values.size() - 1);
}

}  // namespace

MotionsClosedForm ClosedFormRelativeMotions(
    const RobotParams& robot,
    const std::vector<const RelativeMotion*>& motions,
    bool yaw_only) {
  MotionsClosedForm out;
  // Step 1: dtheta = J21 phi_L + J22 phi_R [+ bias dt].
  const int n_yaw = yaw_only ? 3 : 2;
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(n_yaw, n_yaw);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n_yaw);
  for (const RelativeMotion* m : motions) {
    Eigen::VectorXd row(n_yaw);
    row(0) = m->left_rad;
    row(1) = m->right_rad;
    if (yaw_only) row(2) = m->dt_s;
    normal += row * row.transpose();
    rhs += row * m->sensor_motion.yaw_rad;
  }
  if (!WellConditioned(normal)) {
    out.reason =
        "the yaw does not separate the two wheels (turns alone or straights "
        "alone)";
    return out;
  }
  const Eigen::VectorXd j = normal.ldlt().solve(rhs);
  const double j21 = j(0), j22 = j(1);
  const double r_mean_m = 0.5 * robot.MeanDiameterM();
  if (yaw_only) {
    // E_s held at 1: r_L + r_R = 2 r_mean, so b = 2 r_mean / (J22 - J21).
    const double b_m = 2.0 * r_mean_m / (j22 - j21);
    if (!(b_m > 0.0) || !(j21 < 0.0) || !(j22 > 0.0)) {
      out.reason = "the yaw gives a negative wheel radius or axle";
      return out;
    }
    out.errors = {b_m / robot.wheelbase_m, -j22 / j21, 1.0};
    out.gyro_bias_rad_s = j(2);
    out.ok = true;
    return out;
  }
  // Step 2: rows of (R(dtheta) - I) l + b m - c t - s J t = 0 in
  // x = (l_x, l_y, b, c, s).
  Eigen::Matrix<double, 5, 5> M = Eigen::Matrix<double, 5, 5>::Zero();
  for (const RelativeMotion* m : motions) {
    const double dtheta = j21 * m->left_rad + j22 * m->right_rad;
    const double ds_per_b = 0.5 * (-j21 * m->left_rad + j22 * m->right_rad);
    const double half = 0.5 * dtheta;
    const double chord_per_b = ds_per_b * Sinc(half);
    const double c = std::cos(dtheta), s = std::sin(dtheta);
    const double tx = m->sensor_motion.x_m, ty = m->sensor_motion.y_m;
    Eigen::Matrix<double, 2, 5> a;
    a << c - 1.0, -s, chord_per_b * std::cos(half), -tx, ty,  //
        s, c - 1.0, chord_per_b * std::sin(half), -ty, -tx;
    M += a.transpose() * a;
  }
  const Eigen::Matrix3d m_uu = M.topLeftCorner<3, 3>();
  if (!WellConditioned(m_uu)) {
    out.reason =
        "the translations do not determine the axle and the lever arm "
        "(turns alone or straights alone)";
    return out;
  }
  const Eigen::Matrix<double, 3, 2> m_uq = M.topRightCorner<3, 2>();
  const Eigen::Matrix<double, 3, 2> u_per_q = -m_uu.ldlt().solve(m_uq);
  const Eigen::Matrix2d reduced =
      M.bottomRightCorner<2, 2>() + m_uq.transpose() * u_per_q;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(reduced);
  Eigen::Vector2d q = eig.eigenvectors().col(0);
  Eigen::Vector3d u = u_per_q * q;
  if (u(2) < 0.0) {
    q = -q;
    u = -u;
  }
  const double b_m = u(2);
  const double r_left_m = -j21 * b_m, r_right_m = j22 * b_m;
  if (!(b_m > 0.0) || !(r_left_m > 0.0) || !(r_right_m > 0.0)) {
    out.reason = "the motions give a negative wheel radius or axle";
    return out;
  }
  out.errors = {b_m / robot.wheelbase_m,
                r_right_m / r_left_m,
                0.5 * (r_left_m + r_right_m) / r_mean_m};
  out.mount = {u(0), u(1), std::atan2(q(1), q(0))};
  out.ok = true;
  return out;
}

}  // namespace odocal::internal
