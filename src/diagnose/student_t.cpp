#include "virtual_finishing/diagnose/student_t.hpp"

#include <cmath>

namespace vf::diagnose {

namespace {

// The continued fraction of the regularized incomplete beta function I_x(a, b), modified Lentz's
// method; converges fast for x < (a + 1) / (a + b + 2).
double beta_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  constexpr int kMaxTerms = 500;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxTerms; ++m) {
    const double m2 = 2.0 * m;
    double num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    for (int half = 0; half < 2; ++half) {
      d = 1.0 + num * d;
      if (std::abs(d) < kTiny) d = kTiny;
      c = 1.0 + num / c;
      if (std::abs(c) < kTiny) c = kTiny;
      d = 1.0 / d;
      const double step = d * c;
      h *= step;
      if (half == 1 && std::abs(step - 1.0) < kEps) return h;
      num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    }
  }
  return h;
}

double regularized_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_fraction(a, b, x) / a;
  return 1.0 - front * beta_fraction(b, a, 1.0 - x) / b;
}

}  // namespace

double two_sided_p(double t, double dof) {
  if (!std::isfinite(t)) return std::isnan(t) ? 1.0 : 0.0;
  if (!(dof > 0)) return 1.0;  // a variance from one value says nothing of the difference
  if (!(dof < kNormalFromDof)) return std::erfc(std::abs(t) / std::sqrt(2.0));
  return regularized_beta(0.5 * dof, 0.5, dof / (dof + t * t));
}

double welch_dof(double a, double dof_a, double b, double dof_b, double known) {
  if ((a > 0 && !(dof_a > 0)) || (b > 0 && !(dof_b > 0))) return 0.0;  // a variance estimated from nothing
  double spread = 0.0;  // the variance of the summed variance estimate, over 2
  if (a > 0) spread += a * a / dof_a;
  if (b > 0) spread += b * b / dof_b;
  if (!(spread > 0)) return INFINITY;
  const double total = a + b + known;
  return total * total / spread;
}

}  // namespace vf::diagnose
