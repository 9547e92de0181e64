#pragma once
// The fits poise-calibrate makes from what it measured (docs/robot-setup.md, "Calibration"):
// a straight line with its uncertainty (a channel's current against the model's gravity
// torque), and the IMU board's mounting from gravity seen in several known orientations.
// Start-up code: plain arithmetic on small vectors.

#include <Eigen/Core>
#include <vector>

namespace poise::calib {

// y = a + b·x by least squares, with the slope's standard error, the RMS residual and R².
struct LineFit {
  int n = 0;
  double a = 0.0, b = 0.0;
  double se_b = 0.0;  // standard error of b (0 with fewer than 3 points)
  double rms_residual = 0.0;
  double r_squared = 0.0;
  double x_span = 0.0;  // max x − min x
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

// Gravity seen by the accelerometer in K ≥ 4 orientations: u_k the unit "up" direction in the
// imu link's frame (from the model: where the stand held the robot), f_k the mean specific
// force the board measured (its own axes). The board measures f = g·R_SI·u + b (plus a scale
// error per axis): fitted as an affine map f = A·u + b, whose nearest rotation (polar
// decomposition) is R_SI, so a bias in the accelerometer does not tilt the mounting. Needs
// the u_k to span 3-D affinely (not all on one circle of the sphere): else ok = false.
struct MountFit {
  bool ok = false;
  Eigen::Matrix3d R_IS = Eigen::Matrix3d::Identity();  // v_imu_link = R_IS · v_sensor
  Eigen::Vector3d bias_mps2 = Eigen::Vector3d::Zero();
  double g_mps2 = 0.0;               // the fitted gravity (mean singular value of A)
  double rms_residual_mps2 = 0.0;    // of f_k against g·R_SI·u_k + b
};
MountFit fit_mount(const std::vector<Eigen::Vector3d>& u_I, const std::vector<Eigen::Vector3d>& f_S);

// Angle of a rotation (rad), e.g. of R_a · R_bᵀ: how far two rotations differ.
double rotation_angle_rad(const Eigen::Matrix3d& R);

}  // namespace poise::calib
