// The closed-form start of the relative-motions fit (Censi et al. 2013;
// docs/methods.md, "Relative motions", "The closed form").
//
// Step 1, yaw alone: the base's (and the sensor's) yaw over an interval is
//   dtheta = J21 phi_L + J22 phi_R [+ bias dt],  J21 = -r_L / b, J22 = r_R / b
// linear least squares in (J21, J22[, bias]).
// Step 2, the scale and the mount: with J known, the base translation is
// b m_k (m_k known), and S * s_k = o_k * S gives, per interval,
//   (R(dtheta_k) - I) l + b m_k - R(psi) t_k = 0
// linear and homogeneous in x = (l_x, l_y, b, cos psi, sin psi). The
// constrained quadratic min x^T M x subject to cos^2 + sin^2 = 1 is solved
// exactly: (l, b) eliminated by the Schur complement, (cos, sin) the
// eigenvector of the smallest eigenvalue of the reduced 2 x 2 form, its
// sign the one that makes b > 0.
//
// Units & frames: metres, radians, seconds; wheel rotations in radians
// (robot.counts_per_rev = 2 pi); the mount T_b_s in the base frame.
#ifndef ODOCAL_REFINE_RELATIVE_MOTIONS_CLOSED_FORM_H_
#define ODOCAL_REFINE_RELATIVE_MOTIONS_CLOSED_FORM_H_

#include <string>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/types.h"

namespace odocal::internal {

struct MotionsClosedForm {
  bool ok = false;
  std::string reason;            // Why not ok.
  ErrorParams errors;            // E_s = 1 for a yaw-only sensor.
  Pose2 mount;                   // T_b_s (not for a yaw-only sensor).
  double gyro_bias_rad_s = 0.0;  // Yaw-only.
};

// The closed form on 'motions' (all of them: outliers are trimmed by the
// fit that starts here). Not ok, with the reason, when the yaw does not
// separate the two wheels or the translations do not determine the axle
// and the lever arm (turns alone, straights alone, no motion).
MotionsClosedForm ClosedFormRelativeMotions(
    const RobotParams& robot,
    const std::vector<const RelativeMotion*>& motions,
    bool yaw_only);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_RELATIVE_MOTIONS_CLOSED_FORM_H_
