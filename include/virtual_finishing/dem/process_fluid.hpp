// The process fluid as a still pool below a free surface (config/dem.yaml `fluid:`): bodies
// below its level are buoyed and slowed by drag. Issue 5's library names it (viscous drag by the
// process fluid); the study's DEM leaves the fluid out, and so does the default (density 0).
//
// Contacts below the level are wet: their friction coefficient is lowered by `wet_friction`.
//
// The fluid is not solved for: it is at rest in the world frame, which overestimates the drag
// where the fluid would move with the bulk; it does not turn the bodies, and it does not damp
// their impacts (lubricated impacts are a diagnosis mechanism, see docs/diagnosis.md).
#pragma once

#include <algorithm>
#include <cmath>

#include "virtual_finishing/dem/types.hpp"

namespace vf::dem {

struct ProcessFluid {
  double density = 0.0;     // kg/m^3; 0: no fluid
  double viscosity = 1e-3;  // Pa s (water at 20 C)
  double level = 0.0;       // m, world z of the free surface
  double wet_friction = 1.0;  // -, (0, 1]: factor on the friction of contacts below the level

  bool present() const { return density > 0.0; }
  bool lowers_friction() const { return present() && wet_friction < 1.0; }
  // The friction coefficient of a contact at height z (a pair keeps the one of its first step).
  double friction_at(double mu, double z) const { return z < level ? mu * wet_friction : mu; }

  // Share of a body's volume below the level, taking the body as the sphere of its volume
  // (radius r) centred at height z: a spherical cap.
  double submerged_fraction(double z, double r) const {
    const double h = std::clamp(level - (z - r), 0.0, 2.0 * r);
    return h * h * (3.0 * r - h) / (4.0 * r * r * r);
  }

  // Buoyancy plus drag on a body of `volume` and `mass` at height z moving at v through the
  // still fluid, under gravity g. The drag is that of the volume-equivalent sphere
  // (Schiller-Naumann: C_d = 24/Re (1 + 0.15 Re^0.687) up to Re = 1000, 0.44 above), scaled by
  // the submerged share; it is explicit, so it is capped at what stops the body within a step.
  Vec3 force(double volume, double mass, double z, const Vec3& v, const Vec3& g, double dt) const {
    const double r = std::cbrt(3.0 * volume / (4.0 * M_PI));
    const double wet = submerged_fraction(z, r);
    if (wet <= 0.0) return Vec3::Zero();
    const Vec3 buoyancy = -density * wet * volume * g;
    const double speed = v.norm();
    if (!(speed > 0.0)) return buoyancy;
    const double re = density * speed * 2.0 * r / viscosity;
    const double stokes = 6.0 * M_PI * viscosity * r * speed;
    const double drag = re < 1000.0 ? stokes * (1.0 + 0.15 * std::pow(re, 0.687))
                                    : 0.5 * density * 0.44 * M_PI * r * r * speed * speed;
    return buoyancy - std::min(wet * drag, mass * speed / dt) / speed * v;
  }
};

}  // namespace vf::dem
