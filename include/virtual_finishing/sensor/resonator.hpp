// The contact body on its load cell as a damped second-order oscillator (mass on a spring):
//   y'' + 2 zeta w y' + w^2 y = w^2 u,   w = 2 pi f_n,
// u the load on the contact body, y the force the load cell reads. Its static gain is 1.
//
// Discretised exactly at the sample rate for an input held constant over each sample interval
// (zero-order hold): x_{k+1} = Phi x_k + (I - Phi) [u_k, 0]^T, x = [y, y'], Phi = exp(A h).
// The step is evaluated in the deviation form x_{k+1} = [u_k, 0] + Phi (x_k - [u_k, 0]), so a
// constant load u with y = u, y' = 0 stays exactly u: the static gain is 1 to the last bit.
// It is stable for every sample period (|eigenvalues of Phi| = exp(-zeta w h) < 1).
#pragma once

#include <cmath>

namespace vf::sensor {

class Resonator {
 public:
  // Underdamped only: 0 < damping_ratio < 1; natural_frequency_hz > 0, sample_rate_hz > 0.
  Resonator(double natural_frequency_hz, double damping_ratio, double sample_rate_hz);

  // Advances one sample with the input u held over it; returns y at the end of the sample.
  double step(double u) {
    const double d = y_ - u;
    const double y = u + phi_[0][0] * d + phi_[0][1] * v_;
    v_ = phi_[1][0] * d + phi_[1][1] * v_;
    y_ = y;
    return y;
  }
  double output() const { return y_; }
  // Whether the output has died away to within `tolerance` (N) of the held input u: its deviation
  // from u and the part of the next step's deviation its rate carries are both within it. If so
  // it is set exactly at rest (y = u, y' = 0), where step(u) leaves it: after that the output
  // differs from the exact response by a few times `tolerance` at most.
  bool settle(double u, double tolerance) {
    if (!(std::abs(y_ - u) <= tolerance && std::abs(phi_[0][1] * v_) <= tolerance)) return false;  // NaN: not
    y_ = u;
    v_ = 0.0;
    return true;
  }
  // Whether y' = 0, so that step(output()) leaves the state as it is: after settle(u), while u is held.
  bool still() const { return v_ == 0.0; }
  void set_state(double y, double dy_dt) {
    y_ = y;
    v_ = dy_dt;
  }

  // Stationary covariance of the state [y, y'] when u is white noise of unit variance per sample
  // (solves P = Phi P Phi^T + g g^T, g = (I - Phi) [1, 0]^T). stationary(0, 0) is the variance of y.
  double stationary(int i, int j) const { return p_[i][j]; }

 private:
  double phi_[2][2];
  double p_[2][2];
  double y_ = 0.0, v_ = 0.0;
};

}  // namespace vf::sensor
