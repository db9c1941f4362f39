// Student's t distribution, for a difference whose variance is estimated from a few measurements
// or DEM runs: read as normal, a 3.5-sigma difference between six measurements and four DEM runs of
// two settings (11 degrees of freedom) looks ten times less likely than it is, and a comparison of
// fifty observables then finds one where there is none.
#pragma once

namespace vf::diagnose {

// From this many degrees of freedom on, t is read as normal: t and the normal differ there by less
// than 1e-6 in p, and the continued fraction would need more terms than it is given.
constexpr double kNormalFromDof = 1e5;

// Two-sided p of t with `dof` degrees of freedom (infinite: the normal distribution; none: 1).
double two_sided_p(double t, double dof);

// Welch-Satterthwaite degrees of freedom of a sum of variances a + b + known estimated with
// dof_a and dof_b degrees of freedom (`known`: a variance that is not estimated, such as a
// resolution floor). A zero variance adds none of its uncertainty; a positive one estimated from
// no degrees of freedom leaves none (0).
double welch_dof(double a, double dof_a, double b, double dof_b, double known);

}  // namespace vf::diagnose
