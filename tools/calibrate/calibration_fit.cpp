#include "tools/calibrate/calibration_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace poise::calib {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  f.n = static_cast<int>(std::min(x.size(), y.size()));
  if (f.n < 2) return f;
  double mx = 0, my = 0;
  for (int i = 0; i < f.n; ++i) {
    mx += x[static_cast<size_t>(i)];
    my += y[static_cast<size_t>(i)];
  }
  mx /= f.n;
  my /= f.n;
  double sxx = 0, sxy = 0, syy = 0, lo = x[0], hi = x[0];
  for (int i = 0; i < f.n; ++i) {
    const double dx = x[static_cast<size_t>(i)] - mx, dy = y[static_cast<size_t>(i)] - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
    lo = std::min(lo, x[static_cast<size_t>(i)]);
    hi = std::max(hi, x[static_cast<size_t>(i)]);
  }
  f.x_span = hi - lo;
  if (sxx <= 0) return f;
  f.b = sxy / sxx;
  f.a = my - f.b * mx;
  double sse = 0;
  for (int i = 0; i < f.n; ++i) {
    const double r = y[static_cast<size_t>(i)] - (f.a + f.b * x[static_cast<size_t>(i)]);
    sse += r * r;
  }
  f.rms_residual = std::sqrt(sse / f.n);
  f.r_squared = syy > 0 ? 1.0 - sse / syy : 1.0;
  if (f.n > 2) f.se_b = std::sqrt(sse / (f.n - 2) / sxx);
  return f;
}

MountFit fit_mount(const std::vector<Eigen::Vector3d>& u_I, const std::vector<Eigen::Vector3d>& f_S) {
  MountFit m;
  const size_t n = std::min(u_I.size(), f_S.size());
  if (n < 4) return m;
  // Rows [u_kᵀ 1] → f_kᵀ: X (n×4) · P (4×3) = F; A = P.topRows(3)ᵀ, b = P.row(3)ᵀ.
  Eigen::MatrixXd X(static_cast<Eigen::Index>(n), 4), F(static_cast<Eigen::Index>(n), 3);
  for (size_t k = 0; k < n; ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    X.row(r) << u_I[k].transpose(), 1.0;
    F.row(r) = f_S[k].transpose();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < 4) return m;
  // Conditioning: orientations too close together cannot separate a bias from a rotation.
  const Eigen::JacobiSVD<Eigen::MatrixXd> sx(X);
  if (sx.singularValues()(3) < 0.05 * sx.singularValues()(0)) return m;
  const Eigen::MatrixXd P = qr.solve(F);
  const Eigen::Matrix3d A = P.topRows(3).transpose();
  m.bias_mps2 = P.row(3).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> s(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((s.matrixU() * s.matrixV().transpose()).determinant() < 0) D(2, 2) = -1.0;
  const Eigen::Matrix3d R_SI = s.matrixU() * D * s.matrixV().transpose();
  m.R_IS = R_SI.transpose();
  m.g_mps2 = s.singularValues().mean();
  double sse = 0;
  for (size_t k = 0; k < n; ++k) {
    sse += (f_S[k] - (m.g_mps2 * R_SI * u_I[k] + m.bias_mps2)).squaredNorm();
  }
  m.rms_residual_mps2 = std::sqrt(sse / static_cast<double>(n));
  m.ok = true;
  return m;
}

double rotation_angle_rad(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0));
}

}  // namespace poise::calib
