#include "virtual_finishing/diagnose/mechanisms.hpp"

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/number_text.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"

namespace vf::diagnose {

const char* to_string(ActsIn a) {
  switch (a) {
    case ActsIn::Dem: return "DEM contact law";
    case ActsIn::Flow: return "DEM bulk flow";
    case ActsIn::Instrument: return "instrument model";
    case ActsIn::Roughness: return "roughness model";
  }
  return "?";
}

namespace {

struct Definition {
  const char* name;
  const char* physics;
  ActsIn acts_in;
  std::vector<std::pair<const char*, const char*>> parameters;  // name, unit
  std::vector<double ModelParameters::*> fields;
  bool forces, roughness;
  std::vector<std::pair<double, double>> limits;  // what the model accepts for each parameter
};

const std::vector<Definition>& definitions() {
  static const std::vector<Definition> d = {
      {"hertz",
       "Hertzian contact: the normal force grows as the overlap to the power n (1.5 for Hertz) instead of "
       "linearly, so hard impacts are shorter and sharper and soft ones longer than the linear law makes them.",
       ActsIn::Dem, {{"force_exponent", "-"}}, {&ModelParameters::force_exponent}, true, false, {{0.5, 3.0}}},
      {"lubrication",
       "Process fluid between media and surface: the squeezed film damps slow impacts, whose restitution "
       "falls as e (1 - v_c / v_n), so slow contacts press less and fast ones are unchanged.",
       ActsIn::Dem, {{"lubrication_speed", "m/s"}}, {&ModelParameters::lubrication_speed}, true, false, {{0.0, 100.0}}},
      {"media_wear",
       "Media wear: the media lose mass during the process time, so their contact forces and contact work "
       "drift down from one measurement to the next.",
       ActsIn::Dem, {{"wear_rate", "1/h"}}, {&ModelParameters::wear_rate}, true, true, {{0.0, 0.25}}},
      {"zero_offset",
       "Instrument: the load cell reading is offset from zero (drift, a covered contact body), which moves the "
       "effective contact threshold, so weak contacts are lost or noise is counted.",
       ActsIn::Instrument, {{"zero_offset_n", "N"}}, {&ModelParameters::zero_offset_n}, true, false, {{-25.0, 25.0}}},
      {"ringing",
       "Instrument: the contact body on its load cell is damped differently than modelled, so its ringing "
       "after an impact splits hard impacts into several counted contacts (or stops doing so).",
       ActsIn::Instrument, {{"ringing_damping", "-"}}, {&ModelParameters::ringing_damping}, true, false, {{0.001, 0.999}}},
      {"fluid_abrasion",
       "Fine abraded media particles carried in the process fluid machine the surface everywhere, also where "
       "no media piece can touch it.",
       ActsIn::Roughness, {{"fluid_removal", "-"}}, {&ModelParameters::fluid_removal}, false, true, {{0.0, 0.99}}},
      {"sliding_work",
       "Preston-like machining: media sliding over the surface remove material in proportion to the friction "
       "force times the slip speed, which the contact work of pressing in (I_c) leaves out.",
       ActsIn::Roughness, {{"sliding_weight", "-"}}, {&ModelParameters::sliding_weight}, false, true, {{0.0, 100.0}}},
      {"rolling_resistance",
       "Rolling resistance of the media: a torque mu_r R* F_n opposes the rolling of touching media and walls, so "
       "the bulk circulates and tumbles differently and media strike the sensor and the faces at other speeds and rates.",
       ActsIn::Flow, {{"rolling_friction", "-"}}, {&ModelParameters::rolling_friction}, true, true, {{0.0, 1.0}}},
      {"fluid_drag",
       "Viscous drag of the process fluid: media below its level are buoyed and slowed by its drag, so the bulk "
       "there moves slower and presses less, and its contacts strike more gently.",
       ActsIn::Flow, {{"fluid_level_m", "m"}}, {&ModelParameters::fluid_level_m}, true, true, {{0.0, 1.0}}},
  };
  return d;
}

}  // namespace

std::vector<Mechanism> mechanism_library(const dem::YamlReader& section) {
  std::vector<Mechanism> out;
  for (const Definition& d : definitions()) {
    if (!section.has(d.name)) section.fail(d.name, "missing: every mechanism of the library needs its parameter ranges");
    const dem::YamlReader m = section.child(d.name);
    Mechanism mech{d.name, d.physics, d.acts_in, {}, d.forces, d.roughness};
    for (std::size_t i = 0; i < d.parameters.size(); ++i) {
      const std::string key = d.parameters[i].first;
      const std::vector<double> r = m.numbers(key, 2, 2, "a range [lo, hi]");
      const double lo = r[0], hi = r[1];
      const std::string range = "range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
      if (!(lo < hi)) m.fail(key, range + ": lo must be < hi");
      const auto limits = d.limits[i];
      if (!(lo >= limits.first && hi <= limits.second))
        m.fail(key, range + ": must lie within [" + std::to_string(limits.first) + ", " + std::to_string(limits.second) +
                        "] (what the model can take)");
      // The baseline's own machine is the flow candidate at 0: the search's values start there.
      if (d.acts_in == ActsIn::Flow && lo != 0)
        m.fail(key, range + ": must start at 0 (the baseline's machine, which has no " + d.name + ")");
      mech.parameters.push_back({key, d.parameters[i].second, lo, hi, d.fields[i]});
    }
    out.push_back(std::move(mech));
  }
  return out;
}

std::vector<std::string> flow_overrides(const Mechanism& m, double value, double fluid_density) {
  // Exact text: the value the DEM runs with is the one fitted, and it keys their cache.
  using dem::number_text;
  if (m.name == "rolling_resistance") return {"rolling_friction=" + number_text(value)};
  if (m.name == "fluid_drag") return {"dem_overrides.fluid={density: " + number_text(fluid_density) + ", level: " + number_text(value) + "}"};
  throw dem::ConfigError("mechanism '" + m.name + "' does not act on the bulk flow");
}

const Mechanism& find_mechanism(const std::vector<Mechanism>& library, const std::string& name) {
  std::string known;
  for (const Mechanism& m : library) {
    if (m.name == name) return m;
    known += (known.empty() ? "" : ", ") + m.name;
  }
  throw dem::ConfigError("unknown mechanism '" + name + "' (known: " + known + ")");
}

}  // namespace vf::diagnose
