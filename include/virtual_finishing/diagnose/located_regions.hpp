// The located differences of a diagnosis in a form a viewer can place on the bodies: each dRa
// interval across the measured face and each force observable with its verdict. Written by
// vf_diagnose as DIR/regions.yaml; the diagnosis_markers node shows it in rviz.
#pragma once

#include <string>
#include <vector>

#include "virtual_finishing/diagnose/diagnosis.hpp"

namespace vf::diagnose {

struct LocatedRegion {
  std::string setting;
  std::string observable;        // "dra", "peak_force_q90", ...
  std::string part;              // "roughness" (on the measured face) or "force" (on the contact body)
  double x_lo = 0, x_hi = 0;     // m, x_w interval (roughness)
  double recorded = 0, simulated = 0;  // the observable's values (baseline as configured)
  double z = 0;                  // (recorded - simulated) / uncertainty
  double z_after = 0;            // the same after the best candidate's fit
  bool significant = false;      // beyond the uncertainty (Holm)
};

struct LocatedRegions {
  std::string best;              // the best candidate's label
  std::vector<std::string> findings;
  double face_width = 0.02;      // m
  std::vector<LocatedRegion> regions;
};

LocatedRegions located_regions(const DiagnosisResult& r, double face_width);
void write_located_regions(const std::string& path, const LocatedRegions& l);
// Throws ConfigError naming the file and key for a malformed file.
LocatedRegions read_located_regions(const std::string& path);

}  // namespace vf::diagnose
