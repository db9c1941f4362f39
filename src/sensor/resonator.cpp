#include "virtual_finishing/sensor/resonator.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace vf::sensor {

Resonator::Resonator(double natural_frequency_hz, double damping_ratio, double sample_rate_hz) {
  if (!(natural_frequency_hz > 0 && damping_ratio > 0 && damping_ratio < 1 && sample_rate_hz > 0))
    throw std::invalid_argument("Resonator: needs f_n > 0, 0 < damping < 1 and a sample rate > 0");
  const double w = 2.0 * 3.14159265358979323846 * natural_frequency_hz;
  const double sigma = damping_ratio * w;                             // 1/s, decay rate
  const double wd = w * std::sqrt(1.0 - damping_ratio * damping_ratio);  // rad/s, damped frequency
  const double h = 1.0 / sample_rate_hz;
  const double e = std::exp(-sigma * h), c = std::cos(wd * h), s = std::sin(wd * h);
  // exp(A h) for A = [[0, 1], [-w^2, -2 sigma]].
  phi_[0][0] = e * (c + sigma / wd * s);
  phi_[0][1] = e * s / wd;
  phi_[1][0] = -e * w * w / wd * s;
  phi_[1][1] = e * (c - sigma / wd * s);

  // Discrete Lyapunov equation for the symmetric P, unknowns (P00, P01, P11).
  const double a = phi_[0][0], b = phi_[0][1], cc = phi_[1][0], d = phi_[1][1];
  const double g0 = 1.0 - a, g1 = -cc;
  Eigen::Matrix3d m;
  m << 1 - a * a, -2 * a * b, -b * b,          //
      -a * cc, 1 - (a * d + b * cc), -b * d,   //
      -cc * cc, -2 * cc * d, 1 - d * d;
  // Scale the y' unknowns (units 1/s, magnitude ~w) so the system is well conditioned.
  const Eigen::Vector3d scale(1.0, 1.0 / w, 1.0 / (w * w));
  const Eigen::Vector3d q(g0 * g0, g0 * g1 / w, g1 * g1 / (w * w));
  Eigen::Matrix3d ms = scale.asDiagonal() * m * scale.cwiseInverse().asDiagonal();
  const Eigen::Vector3d ps = ms.fullPivLu().solve(q);
  const Eigen::Vector3d p = ps.cwiseQuotient(scale);
  p_[0][0] = p(0);
  p_[0][1] = p_[1][0] = p(1);
  p_[1][1] = p(2);
}

}  // namespace vf::sensor
