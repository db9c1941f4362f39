// The physics a baseline simulation may have left out, as switchable models of the forward model
// (forward_model.hpp). Each mechanism states its physics in one sentence, where it acts (the DEM's
// contact law, the instrument model, the roughness model), and its parameters with physical
// ranges (config/diagnose.yaml). A mechanism at its null value is the baseline.
#pragma once

#include <string>
#include <vector>

namespace vf::dem {
class YamlReader;
}

namespace vf::diagnose {

// Everything the forward model can vary. The two ordinary parameters are what a user tunes first
// to match the headline figures; every candidate explanation gets them fitted too.
struct ModelParameters {
  // Ordinary parameters.
  double stiffness_scale = 1;     // -, multiplies every contact stiffness k_n (f_k / f_k of the baseline)
  double coefficient_scale = 1;   // -, multiplies the roughness law's coefficient (SPEC 9)
  // Mechanisms; the defaults are the baseline's physics (the instrument's from sensor.yaml).
  double force_exponent = 1;      // -, n of F_n = K s_n^n (1: linear, SPEC 5; 1.5: Hertz)
  double lubrication_speed = 0;   // m/s, v_c: a wet impact rebounds with e (1 - v_c / v_n)
  double wear_rate = 0;           // 1/h, media mass lost per hour of process time
  double zero_offset_n = 0;       // N, offset of the load cell reading (zero drift)
  double ringing_damping = 0.3;   // -, damping ratio of the contact body on its load cell
  double fluid_removal = 0;       // -, fraction of Ra removed by fine particles in the fluid over the process
  double sliding_weight = 0;      // -, weight of a contact's friction work added to its W_c (Preston-like)
  // Flow mechanisms (ActsIn::Flow): 0 is the baseline; any other value is another DEM (flow_models.hpp).
  double rolling_friction = 0;    // -, mu_r of every contact (a constant directional torque mu_r R* F_n)
  double fluid_level_m = 0;       // m, world z of the process fluid's free surface (0: no fluid)
};

// Dem: the contact law, replayed from the baseline's contacts; Flow: the bulk flow, which needs DEM
// runs of its own for every value (flow_models.hpp).
enum class ActsIn { Dem, Flow, Instrument, Roughness };
const char* to_string(ActsIn a);  // "DEM contact law", "DEM bulk flow", "instrument model", "roughness model"

struct MechanismParameter {
  std::string name;               // e.g. "force_exponent"
  std::string unit;               // e.g. "-", "m/s"
  double lo = 0, hi = 0;          // physical range searched
  double ModelParameters::*field; // where it goes
};

struct Mechanism {
  std::string name;               // e.g. "hertz"
  std::string physics;            // one sentence
  ActsIn acts_in;
  std::vector<MechanismParameter> parameters;
  bool changes_forces = false;    // changes the force-sensor observables
  bool changes_roughness = false; // changes the dRa profile
};

// The library with the ranges of `mechanisms:` in a diagnose config section (every mechanism must
// be listed there with its parameters' ranges; unknown or missing keys are refused).
std::vector<Mechanism> mechanism_library(const dem::YamlReader& section);

// The experiment overrides that run the baseline's machine with flow mechanism `m` at `value`
// (`fluid_density`, kg/m^3: the fluid the fluid_drag candidate fills in).
std::vector<std::string> flow_overrides(const Mechanism& m, double value, double fluid_density);

// The mechanism named `name` (throws ConfigError listing the known names).
const Mechanism& find_mechanism(const std::vector<Mechanism>& library, const std::string& name);

}  // namespace vf::diagnose
