// The diagnosis (issue 5): the replayed contact physics, the statistics of locating, and blind
// diagnoses of recordings made from a hidden truth on a reduced machine (two settings, short DEM
// runs, short windows): a concealed contact-law mechanism (Hertz, DEM side), a concealed
// instrument mechanism (a zero offset of the load cell) and a null case must be told apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <set>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/diagnose/comparison.hpp"
#include "virtual_finishing/dem/random.hpp"
#include "virtual_finishing/diagnose/dem_population.hpp"
#include "virtual_finishing/diagnose/diagnose_config.hpp"
#include "virtual_finishing/diagnose/diagnosis.hpp"
#include "virtual_finishing/diagnose/forward_model.hpp"
#include "virtual_finishing/diagnose/generator.hpp"
#include "virtual_finishing/diagnose/replay.hpp"
#include "virtual_finishing/diagnose/student_t.hpp"
#include "virtual_finishing/predict/predictor_config.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"

namespace fs = std::filesystem;
using namespace vf::diagnose;

namespace {

const std::string kRoot = VF_SOURCE_DIR;

std::string file_text(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Replaces the first `a` in a config text by `b`; a config that lacks `a` stops the test.
void replace_once(std::string& text, const std::string& a, const std::string& b) {
  const auto at = text.find(a);
  if (at == std::string::npos) throw std::runtime_error("the config has no '" + a + "'");
  text.replace(at, a.size(), b);
}

// A 10 mm ceramic sphere on the sensor at the study's f_k: m* ~ 1.32 g, k_n ~ 7.2e5 N/m, e = 0.95.
SensorContact sphere_impact(double speed) {
  return {true, 0, 0, speed, 7.2e5, 1.32e-3, vf::dem::damping_ratio_from_restitution(0.95)};
}

struct Pulse {
  double impulse, peak, duration;
};

Pulse pulse(const SensorContact& c, const ModelParameters& p, double rate = 2e6) {
  std::vector<double> f(20000, 0.0);
  ReplaySettings s;
  s.reference_speed = 0.5;
  s.steps_per_impact = 400;
  impact_pulse(c, p, s, 1.0, rate, 0.0, f, 0);
  Pulse out{0, 0, 0};
  for (std::size_t i = 0; i < f.size(); ++i) {
    out.impulse += f[i] / rate;
    out.peak = std::max(out.peak, f[i]);
    if (f[i] > 0) out.duration = (i + 1) / rate;
  }
  return out;
}

}  // namespace

TEST(Replay, LinearImpactConservesMomentumAndLastsHalfAPeriod) {
  const SensorContact c = sphere_impact(0.5);
  const Pulse p = pulse(c, ModelParameters{});
  // Impulse m v (1 + e) (wall of infinite mass), duration pi / omega_d, peak ~ v sqrt(k m).
  EXPECT_NEAR(p.impulse, 1.32e-3 * 0.5 * 1.95, 0.02 * 1.32e-3 * 0.5 * 1.95);
  const double zeta = c.damping_ratio;
  const double t = M_PI / (std::sqrt(7.2e5 / 1.32e-3) * std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(p.duration, t, 0.03 * t);
  EXPECT_NEAR(p.peak, 0.5 * std::sqrt(7.2e5 * 1.32e-3), 0.1 * 0.5 * std::sqrt(7.2e5 * 1.32e-3));
  // Linear: the duration does not depend on the speed.
  EXPECT_NEAR(pulse(sphere_impact(2.0), ModelParameters{}).duration, p.duration, 0.03 * p.duration);
}

TEST(Replay, HertzImpactsAreShorterWhenFasterAndMatchTheLinearPeakAtTheReferenceSpeed) {
  ModelParameters hertz;
  hertz.force_exponent = 1.5;
  const Pulse slow = pulse(sphere_impact(0.2), hertz), fast = pulse(sphere_impact(2.0), hertz);
  // Hertz: duration ~ v^(-1/5), so ten times the speed gives 10^(-0.2) = 0.63 of the duration.
  EXPECT_NEAR(fast.duration / slow.duration, std::pow(10.0, -0.2), 0.04);
  EXPECT_NEAR(fast.impulse, 1.32e-3 * 2.0 * 1.95, 0.03 * 1.32e-3 * 2.0 * 1.95);
  const Pulse at_ref = pulse(sphere_impact(0.5), hertz), linear = pulse(sphere_impact(0.5), ModelParameters{});
  EXPECT_NEAR(at_ref.peak, linear.peak, 0.08 * linear.peak);
}

TEST(Replay, LubricationDampsSlowImpactsOnly) {
  ModelParameters wet;
  wet.lubrication_speed = 0.3;
  const Pulse slow_dry = pulse(sphere_impact(0.35), ModelParameters{}), slow_wet = pulse(sphere_impact(0.35), wet);
  const Pulse fast_dry = pulse(sphere_impact(5.0), ModelParameters{}), fast_wet = pulse(sphere_impact(5.0), wet);
  EXPECT_LT(slow_wet.impulse, 0.7 * slow_dry.impulse);  // e from 0.95 to 0.95 * 0.14
  EXPECT_GT(fast_wet.impulse, 0.95 * fast_dry.impulse);
}

// The sensor tumbles: over a measurement the contact body is pressed by the bed as often as its
// share of the case's area says, whichever face a short DEM run happened to see lying down.
TEST(Replay, LastingContactsComeFromTheWholeCaseAtTheContactBodysShare) {
  ContactPopulation p;
  p.simulated_time = 1.0;
  p.contact_body_rate = 50;  // 1/s: 1000 contacts on the case, a share of 5 %
  for (int i = 0; i < 900; ++i) {
    SensorContact c = sphere_impact(0.5);
    c.on_contact_body = false;
    c.duration = 1.3e-4;
    c.peak_force = 3.0;
    p.sensor.push_back(c);
  }
  for (int i = 0; i < 100; ++i) {  // pressed by the bed: 3 ms at 5 N, none on the contact body
    SensorContact c = sphere_impact(0.5);
    c.on_contact_body = false;
    c.duration = 3e-3;
    c.peak_force = 5.0;
    p.sensor.push_back(c);
  }
  ReplaySettings s;
  s.reference_speed = 0.5;
  const double rate = 20000, window = 40;
  const auto load = replay_load(p, ModelParameters{}, s, {window, 0.0}, rate, 11, 0);
  int lasting = 0, run = 0;  // stretches of >= 1.5 ms above 1 N
  for (double f : load) {
    run = f > 1.0 ? run + 1 : 0;
    lasting += run == 30 ? 1 : 0;
  }
  const double expected = 100 * 0.05 * window;  // 200
  EXPECT_NEAR(lasting, expected, 4 * std::sqrt(expected));
  for (auto& c : p.sensor) c.on_contact_body = c.duration > 1e-3;
  EXPECT_EQ(replay_load(p, ModelParameters{}, s, {window, 0.0}, rate, 11, 0), load)
      << "the replay must not depend on which contacts the short DEM run put on the contact body";
}

namespace {

// A population of 1 s on a 20 mm face with one sensor impact, to which a test adds face contacts.
ContactPopulation one_second_on_a_20mm_face() {
  ContactPopulation p;
  p.simulated_time = 1.0;
  p.face_width = 0.02;
  p.contact_body_rate = 10;
  p.sensor.push_back(sphere_impact(0.5));
  return p;
}

}  // namespace

// The simulated dRa is that of all DEM runs' face contacts together: splitting the same contacts
// over two runs does not lower it (single runs' profiles are biased low: the law is concave).
TEST(Predict, SimulatedProfileIsThatOfAllRunsTogether) {
  ContactPopulation whole = one_second_on_a_20mm_face();
  for (int i = 0; i < 40; ++i) whole.face.push_back({0.0005 * i, 2e-6 * (1 + i % 3)});
  ContactPopulation a = whole, b = whole;
  a.face.clear();
  b.face.clear();
  a.simulated_time = b.simulated_time = 0.5;
  for (std::size_t i = 0; i < whole.face.size(); ++i) (i % 2 ? a : b).face.push_back(whole.face[i]);
  const auto sensor = vf::sensor::load_sensor_config(kRoot + "/config/sensor.yaml");
  const auto predictor = vf::predict::load_predictor_config(kRoot + "/config/predictor.yaml");
  SettingPlan plan;
  plan.name = "test";
  for (int i = 0; i <= 20; ++i) plan.x_w.push_back(0.001 * i);
  ForwardSettings fs_;
  fs_.analysis.min_face_contacts = 0;  // 40 contacts over 20 mm: compare every interval
  const ForwardModel one({{whole}}, {plan}, sensor, predictor, fs_), two({{a, b}}, {plan}, sensor, predictor, fs_);
  const auto o1 = one.observe(one.baseline(), 4, false, true, 3), o2 = two.observe(two.baseline(), 4, false, true, 3);
  ASSERT_EQ(o1.size(), o2.size());
  ASSERT_GT(o1.size(), 5u);
  for (std::size_t i = 0; i < o1.size(); ++i) {
    EXPECT_NEAR(o2[i].value, o1[i].value, 1e-9 * o1[i].value) << o1[i].key();
    EXPECT_GT(o2[i].se, 0.0) << o1[i].key();
  }
}

// Preston-like sliding work (the library's sliding_work): the friction work of the face contacts
// adds to their W_c at the mechanism's weight, so dRa rises where the media slid and nowhere else.
TEST(Predict, SlidingWorkRaisesDRaWhereTheMediaSlid) {
  ContactPopulation p;
  p.simulated_time = 1.0;
  p.face_width = 0.02;
  for (int i = 0; i < 200; ++i) {
    FaceContact c{0.0001 * i, 1e-8, 0.0};  // dRa about 27 %, well below the cap
    if (c.x_w > 0.004 && c.x_w < 0.005) c.sliding_work = 1e-7;  // media sliding along the corner
    p.face.push_back(c);
  }
  const auto predictor = vf::predict::load_predictor_config(kRoot + "/config/predictor.yaml");
  const std::vector<double> centres = {0.0045, 0.015};
  ModelParameters preston;
  preston.sliding_weight = 0.5;
  const auto base = dra_profile(p, ModelParameters{}, predictor, centres, 0.0001, 2.0, 0);
  const auto slid = dra_profile(p, preston, predictor, centres, 0.0001, 2.0, 0);
  // At the corner the work is 1 + 0.5 x 10 = 6 times the pressing alone: dRa x 6^0.153.
  EXPECT_NEAR(slid[0] / base[0], std::pow(6.0, predictor.exponent), 1e-3);
  EXPECT_NEAR(slid[1], base[1], 1e-6 * base[1]);  // 10 mm away nothing slid
}

// A contact spreads its work over a kernel width and no further: where no medium reaches the face
// (next to variant B's adapters, spheres of 5 mm radius touch it no closer than 5 mm) the media
// machine nothing, and fluid abrasion is all there is. The interval there is compared although no
// simulated contact is near it.
TEST(Predict, MediaDoNotMachineBeyondTheirReach) {
  ContactPopulation p = one_second_on_a_20mm_face();
  for (int i = 0; i <= 100; ++i) p.face.push_back({0.005 + 1e-4 * i, 1e-8, 0.0});  // x_w 5 .. 15 mm
  const auto predictor = vf::predict::load_predictor_config(kRoot + "/config/predictor.yaml");
  const std::vector<double> centres = {0.0, 0.002, 0.01, 0.019};
  const double kernel = 0.0025;
  const auto dry = dra_profile(p, ModelParameters{}, predictor, centres, kernel, 2.0, 0);
  ModelParameters fluid;
  fluid.fluid_removal = 0.3;
  const auto wet = dra_profile(p, fluid, predictor, centres, kernel, 2.0, 0);
  EXPECT_EQ(dry[0], 0.0);
  EXPECT_EQ(dry[1], 0.0);  // 3 mm from the nearest contact
  EXPECT_EQ(dry[3], 0.0);
  EXPECT_GT(dry[2], 20.0);
  EXPECT_NEAR(wet[0], 30.0, 1e-9);
  EXPECT_NEAR(wet[2], 100.0 - (100.0 - dry[2]) * 0.7, 1e-9);

  SettingPlan plan;
  plan.name = "test";
  for (int i = 0; i <= 20; ++i) plan.x_w.push_back(0.001 * i);
  ForwardSettings settings;
  settings.kernel = kernel;
  const auto sensor = vf::sensor::load_sensor_config(kRoot + "/config/sensor.yaml");
  const ForwardModel model({{p}}, {plan}, sensor, predictor, settings);
  EXPECT_NEAR(model.face_reach(0).first, 0.005, 1e-12);
  EXPECT_NEAR(model.face_reach(0).second, 0.015, 1e-12);
  std::vector<long> compared;  // mm
  for (const Observable& o : model.observe(model.baseline(), 4, false, true, 3)) compared.push_back(std::lround(1e3 * o.x_lo));
  // 0..2 and 18..20 mm (and 20) lie beyond the reach. 2..4 mm holds 2 mm (beyond) and 3 mm, which
  // five contacts are near: neither beyond the reach nor resolved (2.5 on average, fewer than
  // min_face_contacts), so not compared.
  EXPECT_EQ(compared, std::vector<long>({0, 4, 6, 8, 10, 12, 14, 16, 18, 20}));
}

// impulse / peak in a band is that of the primary impacts: the contact body's ringing lobes that
// follow a hard impact last as long as the body's own period whatever the contact law, and a band
// holding both kinds had a median that jumped between them.
TEST(Observables, BandsCompareThePrimaryImpactsNotTheRingingAfterThem) {
  ForceWindow w;
  w.duration = 1.0;
  for (int i = 0; i < 6; ++i) {
    const double t = 0.1 * i;
    w.events.push_back({t, 2e-4, 6.0, 6.0 * 0.12e-3});            // impact: impulse / peak 0.12 ms
    w.events.push_back({t + 4e-4, 1e-4, 5.0, 5.0 * 0.08e-3});     // ringing 0.2 ms after it: 0.08 ms
  }
  SettingData d;
  d.setting = "s";
  d.windows = {w};
  Analysis a;
  auto band = [&] {
    for (const Observable& o : observables(d, a))
      if (o.name == "impulse_over_peak_4_10N") return o.value;
    return double(NAN);
  };
  EXPECT_NEAR(band(), 0.12, 1e-9);
  a.follow_up_gap = 1e-4;  // the lobes now count as impacts of their own: the median falls between
  EXPECT_NEAR(band(), 0.10, 1e-9);
}

// A kept tape reads as the configured instrument with no load, and is as long as asked for, also
// for an instrument without noise (whose tape holds no random numbers to tell its length by).
TEST(NoiseTapes, AreAsLongAsAskedAndReadAsTheConfiguredInstrument) {
  vf::sensor::SensorConfig c = vf::sensor::load_sensor_config(kRoot + "/config/sensor.yaml");
  NoiseTapes tapes(c);
  const auto tape = tapes.get(5, 1000, true);
  ASSERT_TRUE(tape);
  EXPECT_EQ(tape->unloaded_reading.size(), 1000u);
  c.seed = 5;
  vf::sensor::FrontEnd front(c);
  std::vector<std::uint16_t> counts;
  const std::vector<double> no_load(1000, 0.0);
  front.convert(no_load.data(), no_load.size(), counts);
  EXPECT_EQ(tape->unloaded_counts, counts);
  EXPECT_EQ(tapes.get(5, 1000, false), tape);  // kept
  EXPECT_EQ(tapes.get(5, 2000, true)->unloaded_reading.size(), 2000u);
  c.noise_rms_n = c.oscillation_rms_n = 0;
  NoiseTapes silent(c);
  ASSERT_TRUE(silent.get(5, 1000, true));
  EXPECT_EQ(silent.get(5, 2000, true)->unloaded_reading.size(), 2000u);
}

// The peak-force quantiles interpolate between neighbouring order statistics, in any order of the
// events: of the peaks 1..103 N, in an order in which selecting the q25 and q90 elements leaves
// the next larger one out of place, the median is 52 N, q25 26.5, q75 77.5 and q90 92.8 N.
TEST(Observables, PeakQuantilesInterpolateBetweenTheOrderStatistics) {
  ForceWindow w;
  w.duration = 1.0;
  for (int i = 0; i < 103; ++i) {
    const double peak = 1.0 + (i * 53) % 103;  // 1, 54, 4, 57, ...: every value once
    w.events.push_back({0.005 * i, 2e-4, peak, peak * 0.1e-3});
  }
  SettingData d;
  d.setting = "s";
  d.windows = {w};
  std::map<std::string, double> v;
  for (const Observable& o : observables(d, Analysis{})) v[o.name] = o.value;
  EXPECT_DOUBLE_EQ(v.at("peak_force_q50"), 52.0);
  EXPECT_DOUBLE_EQ(v.at("peak_force_q25_over_q50"), 26.5 / 52.0);
  EXPECT_DOUBLE_EQ(v.at("peak_force_q75_over_q50"), 77.5 / 52.0);
  EXPECT_DOUBLE_EQ(v.at("peak_force_q90_over_q50"), 92.8 / 52.0);
}

// A simulated dRa interval whose positions have fewer face contacts near them than the minimum is
// not compared: a profile from a handful of contacts only shows where they landed. Recorded
// profiles keep every interval.
TEST(Observables, ProfileIntervalsTheSimulationHardlyTouchedAreNotCompared) {
  SettingData sim;
  sim.setting = "s";
  sim.profile.x_w = {0.0, 0.001, 0.002, 0.003};
  sim.profile.dra = {{10, 11, 12, 13}, {11, 12, 13, 14}};
  sim.profile.expected = {10.5, 11.5, 12.5, 13.5};
  sim.profile.replicates = true;
  sim.profile.contacts_near = {8, 6, 5, 4};  // interval 0..2 mm: 7, interval 2..4 mm: 4.5
  Analysis a;
  a.interval = 0.002;
  a.min_face_contacts = 5;
  auto intervals = [&](const SettingData& d) {
    std::vector<double> lo;
    for (const Observable& o : observables(d, a))
      if (o.name == "dra") lo.push_back(o.x_lo);
    return lo;
  };
  EXPECT_EQ(intervals(sim), std::vector<double>({0.0}));
  SettingData real = sim;
  real.profile.replicates = false;
  real.profile.expected.clear();
  real.profile.contacts_near.clear();
  EXPECT_EQ(intervals(real), std::vector<double>({0.0, 0.002}));
  a.min_face_contacts = 0;
  EXPECT_EQ(intervals(sim), std::vector<double>({0.0, 0.002}));
  // Where no medium reaches, no contact is not chance: compared.
  a.min_face_contacts = 5;
  sim.profile.contacts_near = {8, 6, 0, 0};
  sim.profile.unreached = {0, 0, 1, 1};
  EXPECT_EQ(intervals(sim), std::vector<double>({0.0, 0.002}));
  sim.profile.unreached = {0, 0, 0, 1};  // a spot inside the span that no contact happened to touch
  EXPECT_EQ(intervals(sim), std::vector<double>({0.0}));
}

// Readings at 0..4 mm in 2 mm intervals: the last interval holds x_w = 4 mm alone and says so
// (it was labelled 4..6 mm, beyond the face).
TEST(Observables, TheLastProfileIntervalEndsWithTheFace) {
  SettingData real;
  real.setting = "s";
  real.profile.x_w = {0.0, 0.001, 0.002, 0.003, 0.004};
  real.profile.dra = {{10, 11, 12, 13, 14}, {11, 12, 13, 14, 15}};
  Analysis a;
  a.interval = 0.002;
  std::vector<std::string> labels;
  for (const Observable& o : observables(real, a))
    if (o.name == "dra") labels.push_back(o.interval_text());
  EXPECT_EQ(labels, std::vector<std::string>({"0..2 mm", "2..4 mm", "4 mm"}));
}

// Where no medium reaches, the simulation's dRa is certain: its variance is not pooled with that of
// the intervals the media reach, and an interval that spreads more than their pool keeps its own. A recorded profile's scatter is pooled over its intervals: three
// workpieces can agree by chance in one of them, which would then look certain. A reading scatters
// in proportion to the Ra it reads, so the pooled scatter is relative to Ra / Ra0 = 1 - dRa.
TEST(Locate, ProfileVariancesArePooledWhereTheyAreAlike) {
  std::vector<Observable> sim = {{"s", "dra", "%", "roughness", 0.000, 0.002, 0.0, 0.0, 0.0, 8},
                                 {"s", "dra", "%", "roughness", 0.002, 0.004, 60.0, 4.0, 9.0, 8},
                                 {"s", "dra", "%", "roughness", 0.004, 0.006, 70.0, 2.0, 5.0, 8}};
  sim[0].beyond_reach = true;
  sim[1].dof = sim[2].dof = 3;
  const SimulationVariance v = simulation_variance(sim, 2.0);
  EXPECT_EQ(v.at(sim[0].key()).variance, 0.0);
  // The interval whose runs spread more than the pool (4 against sqrt(10)) keeps its own variance and
  // degrees of freedom (next to the edge of the media's reach); the other is given the pool's.
  EXPECT_NEAR(v.at(sim[1].key()).variance, 2.0 * 16.0, 1e-12);
  EXPECT_EQ(v.at(sim[1].key()).dof, 3.0);
  EXPECT_NEAR(v.at(sim[2].key()).variance, 2.0 * (16.0 + 4.0) / 2.0, 1e-12);
  EXPECT_EQ(v.at(sim[2].key()).dof, 6.0);

  SettingData real;
  real.setting = "s";
  real.profile.x_w = {0.0, 0.001, 0.002, 0.003};
  real.profile.dra = {{10, 10, 50, 52}, {10, 10, 58, 60}, {10, 10, 54, 56}};  // the first interval agrees exactly
  Analysis a;
  a.interval = 0.002;
  std::vector<double> se;
  for (const Observable& o : observables(real, a))
    if (o.name == "dra") se.push_back(o.se);
  ASSERT_EQ(se.size(), 2u);
  // The second interval: dRa 55 %, sd 4 over 3 workpieces, relative to Ra / Ra0 = 0.45; the first
  // reads 10 %, Ra / Ra0 = 0.9, twice as high, so it scatters twice as much.
  const double relative = std::sqrt((0.0 + 16.0 / 3.0 / (0.45 * 0.45)) / 2.0);
  EXPECT_NEAR(se[1], relative * 0.45, 1e-9);
  EXPECT_NEAR(se[0], relative * 0.9, 1e-9);
}

TEST(Locate, HolmCorrectionAndAgreement) {
  std::vector<Observable> real, sim;
  for (int i = 0; i < 10; ++i) {
    real.push_back({"s", "o" + std::to_string(i), "N", "force", 0, 0, i == 0 ? 5.0 : 0.1 * (i % 3), 1.0, 1.0, 6});
    sim.push_back({"s", "o" + std::to_string(i), "N", "force", 0, 0, 0.0, 0.0, 0.0, 6});
  }
  const Comparison c = compare(real, sim, {}, 0.05);
  ASSERT_EQ(c.differences.size(), 10u);
  EXPECT_EQ(c.significant, 1);  // z = 5 survives ten comparisons, z = 0.2 does not
  EXPECT_TRUE(c.differences[0].significant);
  EXPECT_NEAR(c.differences[0].p_adjusted, 10 * std::erfc(5 / std::sqrt(2.0)), 1e-3 * 10 * std::erfc(5 / std::sqrt(2.0)));
  real[0].value = 2.5;  // p = 0.012 alone, 0.12 after ten comparisons
  EXPECT_EQ(compare(real, sim, {}, 0.05).significant, 0);
}

// Student's t against its tables (two-sided 5 % points of 1, 5 and 10 degrees of freedom, the
// 0.1 % point of 10), the normal distribution without a limit, and Welch-Satterthwaite's degrees of
// freedom of a sum of two estimated variances.
TEST(Locate, StudentsTMatchesItsTables) {
  EXPECT_NEAR(two_sided_p(12.7062, 1), 0.05, 1e-5);
  EXPECT_NEAR(two_sided_p(-2.57058, 5), 0.05, 1e-5);
  EXPECT_NEAR(two_sided_p(2.22814, 10), 0.05, 1e-5);
  EXPECT_NEAR(two_sided_p(4.58689, 10), 0.001, 1e-7);
  EXPECT_NEAR(two_sided_p(1.959964, INFINITY), 0.05, 1e-6);
  EXPECT_NEAR(two_sided_p(3.0, 1e5), std::erfc(3.0 / std::sqrt(2.0)), 1e-6);
  EXPECT_NEAR(two_sided_p(1.0, 10), 0.340893, 1e-6);  // the other branch of the continued fraction
  EXPECT_NEAR(two_sided_p(0.0, 5), 1.0, 1e-12);
  EXPECT_EQ(two_sided_p(3.0, 0), 1.0);
  EXPECT_NEAR(welch_dof(1, 5, 1, 6, 0), 4.0 / (1.0 / 5 + 1.0 / 6), 1e-12);
  EXPECT_NEAR(welch_dof(1, 5, 0, 6, 1), 4.0 * 5, 1e-12);  // the known variance adds certainty
  EXPECT_EQ(welch_dof(0, 5, 0, 6, 1), INFINITY);
  EXPECT_EQ(welch_dof(1, 0, 1, 6, 0), 0.0);
}

// Six measurements against four DEM runs of each of two settings (their variances pooled would have six
// degrees of freedom, given here): among twenty comparisons, a difference of 3.8 standard errors is what those few degrees
// of freedom make of chance now and then (t with 10.9: p 0.003, 0.06 after Holm); read as normal it
// stood (1.4e-4, 0.003). From many measurements and runs it stands. The degrees of freedom come from
// the observables: windows or workpieces less one (pooled over a profile's intervals), runs less one.
TEST(Locate, AVarianceFromFewMeasurementsIsReadWithItsDegreesOfFreedom) {
  auto significant = [](double dof_real, double dof_sim) {
    std::vector<Observable> real, sim;
    for (int i = 0; i < 20; ++i) {
      real.push_back({"s", "o" + std::to_string(i), "N", "force", 0, 0, i == 0 ? 3.8 : 0.0, std::sqrt(0.5), 1.0, 6});
      sim.push_back({"s", "o" + std::to_string(i), "N", "force", 0, 0, 0.0, std::sqrt(0.5), 0.0, 8});
      real.back().dof = dof_real;
      sim.back().dof = dof_sim;
    }
    const Comparison c = compare(real, sim, simulation_variance(sim, 1.0), 0.05);
    EXPECT_NEAR(c.differences[0].z, 3.8, 1e-2);
    return c.significant;
  };
  EXPECT_EQ(significant(5, 6), 0);
  EXPECT_EQ(significant(500, 600), 1);

  SettingData real;
  real.setting = "s";
  real.profile.x_w = {0.0, 0.001, 0.002, 0.003};
  real.profile.dra = {{10, 12, 50, 52}, {11, 10, 58, 60}, {10, 11, 54, 56}};
  Analysis a;
  a.interval = 0.002;
  ASSERT_EQ(observables(real, a).size(), 2u);
  for (const Observable& o : observables(real, a)) EXPECT_EQ(o.dof, 4.0) << o.key();  // 2 + 2, pooled
  SettingData sim = real;
  sim.profile.replicates = true;
  sim.profile.dra.push_back({10, 10, 50, 50});  // four replicates of two DEM runs
  sim.dem_runs = 2;
  ASSERT_EQ(observables(sim, a).size(), 2u);
  for (const Observable& o : observables(sim, a)) EXPECT_EQ(o.dof, 1.0) << o.key();
  ForceWindow w;
  w.duration = 1.0;
  for (int i = 0; i < 20; ++i) w.events.push_back({0.01 * i, 2e-4, 6.0 + i % 3, (6.0 + i % 3) * 0.1e-3});
  SettingData windows;
  windows.setting = "s";
  for (int k = 0; k < 6; ++k) {
    w.process_time_h = k;
    windows.windows.push_back(w);
  }
  std::set<std::string> seen;
  for (const Observable& o : observables(windows, a)) {
    EXPECT_EQ(o.dof, o.name == "peak_force_drift" ? 4.0 : 5.0) << o.key();  // six windows; a line through them
    seen.insert(o.name);
  }
  EXPECT_TRUE(seen.count("peak_force_drift") && seen.count("event_rate"));
}

namespace {

// Loading `config` with `override` must fail with a ConfigError that names `key`.
void expect_refused(const std::string& config, const std::string& override, const std::string& key,
                    const std::string& what) {
  try {
    load_diagnose_config(config, {override});
    ADD_FAILURE() << what << " was accepted: " << override;
  } catch (const vf::dem::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(DiagnoseConfig, BadValuesAreRefusedByName) {
  const fs::path dir = fs::temp_directory_path() / ("vf_diag_cfg_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string good = (dir / "good.yaml").string();
  std::ofstream(good) << file_text(kRoot + "/config/diagnose.yaml");
  EXPECT_NO_THROW(load_diagnose_config(good));
  expect_refused(good, "diagnose.mechanisms.hertz.force_exponent=[1.6, 1.0]", "force_exponent", "a reversed range");
  expect_refused(good, "diagnose.generator.population_seed=1", "population_seed", "the truth's DEM seed equal to the tool's");
  expect_refused(good, "diagnose.replay.min_face_contacts=-1", "min_face_contacts", "a negative face contact minimum");
  expect_refused(good, "diagnose.mechanisms.rolling_resistance.rolling_friction=[0.01, 0.1]", "rolling_friction",
                 "a flow candidate's range that leaves out the baseline's 0");
  expect_refused(good, "diagnose.rank.flow_values=-1", "flow_values", "a negative number of flow values");
  expect_refused(good, "diagnose.replay.peak_bands_n=[4, 1.5, 10]", "peak_bands_n", "peak bands out of order");
  expect_refused(good, "diagnose.locate.replication_z=-1", "replication_z", "a negative replication level");
  fs::remove_all(dir);
}

// ---- Blind diagnoses on a reduced machine -------------------------------------------------------

namespace {

struct ReducedCase {
  fs::path dir, cache;
  DiagnoseConfig config;
  vf::sensor::SensorConfig sensor;
  vf::predict::PredictorConfig predictor;
  std::vector<RecordedSetting> settings;
};

fs::path reduced_case_dir() { return fs::temp_directory_path() / ("vf_diagnose_" + std::to_string(::getpid())); }

// The reduced case's fills and DEM populations are this run's own: a cache kept between runs of
// the suite is keyed by the config texts, not by the engine, and would hide a change of the DEM.
class RemoveTheReducedCase : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(reduced_case_dir()); }
};
::testing::Environment* const kRemoveTheReducedCase = ::testing::AddGlobalTestEnvironment(new RemoveTheReducedCase);

// 1 kg of media, 0.4 s of DEM per run, two settings, four DEM runs for the tool and four others
// (other seeds, other fills) for the truth, 3 s replay windows: a few minutes of DEM on 2 cores.
ReducedCase& reduced() {
  static ReducedCase c = [] {
    ReducedCase r;
    r.dir = reduced_case_dir();
    r.cache = r.dir / "populations";
    fs::create_directories(r.dir);
    std::string text = file_text(kRoot + "/config/experiments/diagnose_machine.yaml");
    auto replace = [&](const std::string& a, const std::string& b) { replace_once(text, a, b); };
    replace("materials: ../", "materials: " + kRoot + "/config/");
    replace("dem: ../", "dem: " + kRoot + "/config/");
    replace("machine: ../", "machine: " + kRoot + "/config/");
    replace("meshes_dir: ../../", "meshes_dir: " + kRoot + "/");
    replace("media_file: ../", "media_file: " + kRoot + "/config/");
    replace("workpieces_file: ../", "workpieces_file: " + kRoot + "/config/");
    replace("media_mass: 1.5", "media_mass: 1.0");
    replace("duration: 1.0", "duration: 0.4");
    replace("fill_cache: ../../results/fills", "fill_cache: " + (r.dir / "fills").string());
    const fs::path machine = r.dir / "machine.yaml";
    std::ofstream(machine) << text;
    r.config = load_diagnose_config(kRoot + "/config/diagnose.yaml",
                                    // Two runs at once whatever the config's default: the suite's
                                    // runs are the side-by-side half of RunsSideBySideGiveWhatTheyGiveOneAtATime.
                                    {"diagnose.baseline=" + machine.string(), "diagnose.population.runs=4",
                                     "diagnose.population.parallel_runs=2",
                                     "diagnose.population.cache=" + r.cache.string(), "diagnose.generator.population_runs=4", "diagnose.rank.fit_replicates=4",
                                     "diagnose.replay.window_s=3", "diagnose.rank.uncertainty_replicates=8"});
    r.sensor = vf::sensor::load_sensor_config(r.config.sensor_config);
    r.predictor = vf::predict::load_predictor_config(r.config.predictor_config);
    r.settings = {{"RS 11 G 120", "RS 11 G", 120, {}}, {"RS 11 G 160", "RS 11 G", 160, {}}};
    return r;
  }();
  return c;
}

std::vector<SettingRuns> runs(const ReducedCase& c, unsigned long first_seed, int count) {
  return setting_runs(c.config, c.settings, first_seed, count, nullptr);
}

}  // namespace

TEST(FlowCandidates, TheirMachineGetsTheValueExactlyInItsShortestText) {
  const DiagnoseConfig c = load_diagnose_config(kRoot + "/config/diagnose.yaml");
  const Mechanism& rolling = find_mechanism(c.mechanisms, "rolling_resistance");
  EXPECT_EQ(flow_overrides(rolling, 0.05, 1000.0), (std::vector<std::string>{"rolling_friction=0.05"}));
  EXPECT_EQ(flow_overrides(find_mechanism(c.mechanisms, "fluid_drag"), 0.02, 1000.0),
            (std::vector<std::string>{"dem_overrides.fluid={density: 1000, level: 0.02}"}));
  // A fitted value keeps every digit it needs: the DEM runs at the value that was fitted.
  const double fitted = 0.05 + 0.0180339887498948;
  const std::string text = flow_overrides(rolling, fitted, 1000.0).front();
  EXPECT_EQ(std::stod(text.substr(text.find('=') + 1)), fitted) << text;
  EXPECT_THROW(flow_overrides(find_mechanism(c.mechanisms, "hertz"), 1.5, 1000.0), vf::dem::ConfigError);
}

// The DEM stage's runs side by side, each on one engine thread, give what they give one at a time
// on all cores: the runs share no state, a run depends neither on the thread count nor on whether
// it poured its fill itself (seed 1 at 120 min^-1) or read the one another run poured (seed 1 at 160).
// The side-by-side runs are the suite's own (seeds 1 and 2 of both settings, as the DEM stage
// makes them for the blind diagnoses below, which then read them from the cache).
TEST(DemStage, RunsSideBySideGiveWhatTheyGiveOneAtATime) {
  const ReducedCase& c = reduced();
  ASSERT_GE(c.config.population_runs, 2);
  const auto side_by_side = runs(c, c.config.population_seed, 2);  // [setting][seed]
  const fs::path dir = c.dir / "one_at_a_time";
  fs::create_directories(dir);
  std::string text = file_text(c.config.baseline);
  replace_once(text, "fill_cache: " + (c.dir / "fills").string(), "fill_cache: " + (dir / "fills").string());
  const std::string machine = (dir / "machine.yaml").string();
  std::ofstream(machine) << text;
  const unsigned long seed = c.config.population_seed;
  std::vector<PopulationRequest> requests;
  for (const auto& [rpm, s] : {std::pair{120.0, seed}, {120.0, seed + 1}, {160.0, seed}})
    requests.push_back({machine, "RS 11 G " + std::to_string(int(rpm)), "RS 11 G", rpm, c.config.run_stiffness_factor, s, ""});
  const auto one_at_a_time = dem_populations(requests, 1, nullptr);
  ASSERT_EQ(one_at_a_time.size(), requests.size());
  const ContactPopulation* paired[] = {&side_by_side[0][0], &side_by_side[0][1], &side_by_side[1][0]};
  auto text_of = [&](const ContactPopulation& p, const std::string& name) {
    const fs::path file = dir / (name + ".csv");
    write_population(file.string(), p);
    return file_text(file);
  };
  std::vector<std::string> one_texts;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const ContactPopulation& made = one_at_a_time[i];
    one_texts.push_back(text_of(made, "one_" + std::to_string(i)));
    EXPECT_EQ(one_texts.back(), text_of(*paired[i], "side_" + std::to_string(i))) << "request " << i;
    EXPECT_FALSE(made.sensor.empty());
    // Face contacts lie on the face. Inside variant B's channel (away from its open ends, where
    // media from outside touch the face's edge) a 10 mm sphere (RS 11 G) touches the floor no
    // nearer than its radius to an adapter's wall; 0.3 mm is more than the overlap with steel.
    // (Contacts on the face's edge lie up to a few um beyond it: 10 um is allowed.)
    const double w = made.face_width, r = 0.005, edge = 1e-5;
    for (const FaceContact& f : made.face) {
      EXPECT_GE(f.x_w, -edge);
      EXPECT_LE(f.x_w, w + edge);
      EXPECT_GE(f.y_w, -edge);
      EXPECT_LE(f.y_w, w + edge);
      if (f.y_w > 5e-4 && f.y_w < w - 5e-4) {
        EXPECT_GT(f.x_w, r - 3e-4) << "request " << i;
        EXPECT_LT(f.x_w, w - r + 3e-4) << "request " << i;
      }
    }
  }
  EXPECT_NE(one_texts[0], one_texts[1]);  // another seed is another run
}

// A population says how many bodies its run lost over the bowl's wall, through its file; merged
// runs sum it; a file of version 3, written before the count was kept, says nothing (-1).
TEST(DemStage, APopulationKeepsTheBodiesItsRunLost) {
  const fs::path dir = fs::temp_directory_path() / ("vf_lost_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  ContactPopulation p;
  p.setting = "RS 11 G 160";
  p.simulated_time = 1.0;
  p.face_width = 0.02;
  p.bodies_lost = 2;
  const std::string file = (dir / "p.csv").string();
  write_population(file, p);
  EXPECT_EQ(read_population(file).bodies_lost, 2);

  std::string text = file_text(file);
  replace_once(text, "bodies_lost,2\n", "");
  replace_once(text, "# vf contact population 4", "# vf contact population 3");
  std::ofstream(file) << text;
  const ContactPopulation old = read_population(file);
  EXPECT_EQ(old.bodies_lost, -1);

  ContactPopulation none = p, one = p;
  none.bodies_lost = 0;
  one.bodies_lost = 1;
  EXPECT_EQ(merge_runs({p, none, one}).bodies_lost, 3);
  EXPECT_EQ(merge_runs({p, old}).bodies_lost, -1);

  EXPECT_EQ(lost_bodies_finding({none, none}), "");
  const std::string f = lost_bodies_finding({p, none, one, old});
  EXPECT_EQ(f.rfind("RS 11 G 160: 2 of the 4 DEM runs lost bodies over the bowl's wall (3 in all", 0), 0u) << f;
  EXPECT_NE(f.find("1 of the runs, read from cache files written before this was counted, do not say"), std::string::npos) << f;
  fs::remove_all(dir);
}

// The DEM's runs are kept while the baseline's values stay: a comment or the layout of a file
// it names may change, a value may not. Keyed by the text, a comment edit in dem.yaml threw
// away hours of runs.
TEST(DemStage, APopulationIsKeptUntilAValueOfTheBaselineChanges) {
  const fs::path dir = fs::temp_directory_path() / ("vf_cache_key_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string dem_text = file_text(kRoot + "/config/dem.yaml");
  std::ofstream(dir / "dem.yaml") << dem_text;
  std::ofstream(dir / "experiment.yaml") << "experiment: machine  # the baseline\ndem: dem.yaml\n";
  const PopulationRequest r{(dir / "experiment.yaml").string(), "RS 11 G 120", "RS 11 G", 120, 0, 1, ""};
  const std::string kept = population_cache_name(r);

  std::ofstream(dir / "dem.yaml") << "# a note on the engine\n" << dem_text << "\n# and another\n";
  std::ofstream(dir / "experiment.yaml") << "experiment:   machine\n\ndem: dem.yaml   # the engine\n";
  EXPECT_EQ(population_cache_name(r), kept);

  std::string changed = dem_text;
  replace_once(changed, "skin: 0.25 ", "skin: 0.3  ");
  std::ofstream(dir / "dem.yaml") << changed;
  EXPECT_NE(population_cache_name(r), kept);
  PopulationRequest other_seed = r;
  other_seed.seed = 2;
  std::ofstream(dir / "dem.yaml") << dem_text;
  EXPECT_EQ(population_cache_name(r), kept);
  EXPECT_NE(population_cache_name(other_seed), kept);
  fs::remove_all(dir);
}

// A mesh regenerated with other dimensions is another machine though no YAML value changed: the
// bowl's, the disc's and each piece's mesh count by their bytes.
TEST(DemStage, APopulationIsRemadeWhenAMeshOfTheMachineChanges) {
  const fs::path dir = fs::temp_directory_path() / ("vf_mesh_key_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "meshes");
  for (const char* mesh : {"bowl_wall.stl", "disc.stl", "force_sensor.stl"})
    fs::copy_file(kRoot + "/meshes/" + mesh, dir / "meshes" / mesh);
  std::ofstream(dir / "experiment.yaml")
      << "experiment: machine\nmachine:\n  machine: " << kRoot << "/config/machine.yaml\n  meshes_dir: meshes\n"
      << "  media_file: " << kRoot << "/config/media.yaml\n"  // the media type is the run's (machine.media)
      << "  workpieces_file: " << kRoot << "/config/workpieces.yaml\n"
      << "  workpieces:\n    - {type: sensor, position: [0.1, 0.0, 0.08]}\n";
  const PopulationRequest r{(dir / "experiment.yaml").string(), "RS 11 G 120", "RS 11 G", 120, 1e-3, 1, ""};
  const std::string kept = population_cache_name(r);
  EXPECT_EQ(population_cache_name(r), kept);
  for (const char* mesh : {"bowl_wall.stl", "disc.stl", "force_sensor.stl"}) {
    const fs::path file = dir / "meshes" / mesh;
    const std::string bytes = file_text(file.string());
    std::ofstream(file, std::ios::binary) << bytes << ' ';
    EXPECT_NE(population_cache_name(r), kept) << mesh;
    std::ofstream(file, std::ios::binary) << bytes;
    EXPECT_EQ(population_cache_name(r), kept) << mesh;
  }
  // A mesh that is gone is named, with the experiment whose machine needs it.
  fs::remove(dir / "meshes" / "disc.stl");
  try {
    population_cache_name(r);
    ADD_FAILURE() << "a missing mesh was not refused";
  } catch (const vf::dem::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("disc.stl"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("experiment.yaml"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// A flow candidate's DEM runs are another machine: the same seed with rolling resistance in it
// gives other contacts (in the sensor's and the faces' statistics, not just a reshuffle), is
// cached under its own name, and reads back as it was made.
TEST(DemStage, AFlowCandidatesRunsAreAnotherMachine) {
  const ReducedCase& c = reduced();
  // The plain run is the suite's own (seed 1 at 120 min^-1, in its cache); the candidate's goes to a cache of its own.
  const fs::path cache = c.dir / "flow_cache";
  PopulationRequest plain{c.config.baseline, "RS 11 G 120", "RS 11 G", 120, c.config.run_stiffness_factor,
                          c.config.population_seed, c.cache.string()};
  PopulationRequest rolling = plain;
  rolling.cache_dir = cache.string();
  rolling.overrides = {"rolling_friction=0.1"};
  const ContactPopulation a = dem_population(plain, nullptr), b = dem_population(rolling, nullptr);
  EXPECT_NE(population_cache_name(rolling), population_cache_name(plain));
  EXPECT_EQ(std::distance(fs::directory_iterator(cache), fs::directory_iterator{}), 1);
  EXPECT_TRUE(fs::exists(cache / population_cache_name(rolling)));
  auto mean_speed = [](const ContactPopulation& p) {
    double sum = 0;
    for (const SensorContact& s : p.sensor) sum += s.approach_speed;
    return sum / p.sensor.size();
  };
  std::cout << "mean approach speed on the sensor: " << mean_speed(a) << " m/s without, " << mean_speed(b)
            << " m/s with rolling resistance 0.1; sensor contacts " << a.sensor.size() << " and " << b.sensor.size()
            << "; face contacts " << a.face.size() << " and " << b.face.size() << '\n';
  EXPECT_NE(mean_speed(a), mean_speed(b));
  const ContactPopulation again = dem_population(rolling, nullptr);
  EXPECT_EQ(again.sensor.size(), b.sensor.size());
  EXPECT_EQ(mean_speed(again), mean_speed(b));
}

namespace {

// The generator's machine: the truth's DEM runs of each setting merged, as real data come from one long process.
ForwardModel truth_machine(const ReducedCase& c) {
  auto truth_runs = runs(c, c.config.generator.population_seed, c.config.generator.population_runs);
  for (auto& setting : truth_runs) setting = {merge_runs(setting)};
  const double face = truth_runs.front().front().face_width;
  return ForwardModel(std::move(truth_runs), generator_plans(c.settings, c.config, c.sensor, face), c.sensor, c.predictor,
                      c.config.forward);
}

// Generates recordings from `truth` and diagnoses them blind; returns the diagnosis.
// `tool_change` (optional) changes the tool's config, never the truth's.
DiagnosisResult blind_case(const std::string& name, const TruthSpec& truth, GeneratedTruth& hidden,
                           const std::function<void(DiagnoseConfig&)>& tool_change = nullptr) {
  ReducedCase& c = reduced();
  const fs::path dir = c.dir / name;
  // The truth's machine goes before the tool's comes (the fits keep instrument noise in memory).
  hidden = generate_recordings(truth_machine(c), c.config, c.settings, truth, c.sensor, dir.string(), 7);
  // The tool sees the recordings and the baseline, nothing else.
  const Recordings rec = read_recordings((dir / "recordings.yaml").string());
  DiagnoseConfig tool_config = c.config;
  if (tool_change) tool_change(tool_config);
  const ForwardModel tool(runs(c, c.config.population_seed, c.config.population_runs), plans_of(rec), c.sensor,
                          c.predictor, tool_config.forward);
  return diagnose(tool, load_recordings(rec, c.sensor), tool_config, 1);
}

// The candidates as ranked, for a failure message: which one came first, and by how much.
std::string ranking_summary(const DiagnosisResult& r) {
  std::ostringstream out;
  out << "located " << r.before.significant << "; ranking (delta BIC, chi^2):";
  for (const Fit& f : r.ranking) out << ' ' << f.label << " (" << f.delta_bic << ", " << f.chi2 << ')';
  std::vector<const Difference*> strongest;
  for (const Difference& d : r.before.differences) strongest.push_back(&d);
  std::sort(strongest.begin(), strongest.end(), [](const Difference* a, const Difference* b) { return a->p < b->p; });
  out << "; strongest differences (z, degrees of freedom, p adjusted):";
  for (std::size_t i = 0; i < std::min<std::size_t>(3, strongest.size()); ++i)
    out << ' ' << strongest[i]->real.key() << " (" << strongest[i]->z << ", " << strongest[i]->dof << ", " << strongest[i]->p_adjusted << ')';
  return out.str();
}

// The ranking's fit of that label, or nullptr.
const Fit* ranked(const DiagnosisResult& r, const std::string& label) {
  const auto f = std::find_if(r.ranking.begin(), r.ranking.end(), [&](const Fit& x) { return x.label == label; });
  return f == r.ranking.end() ? nullptr : &*f;
}

// The finding that says the DEM stage's realisations, not the recordings, decided against
// candidates that beat the baseline on the tool's own runs ("" when there is none).
std::string undecided_finding(const DiagnosisResult& r) {
  for (const std::string& f : r.findings)
    if (f.rfind("The DEM stage decides here, not the recordings: ", 0) == 0) return f;
  return "";
}

FittedValue fitted(const DiagnosisResult& r, const std::string& parameter) {
  if (const Fit* f = ranked(r, r.best))
    for (const FittedValue& v : f->values)
      if (v.name == parameter) return v;
  FittedValue none;
  none.name = parameter;
  none.value = NAN;
  return none;
}

// A single mechanism fitted at its null value is the baseline's physics with its own refit of the
// ordinary parameters: with the baseline's fitted to convergence, it gains nothing. (When the
// baseline's fit stopped after one pass, such fits came out up to 29 better in chi^2 in the offset
// case, and a mechanism could be named for the baseline's unfinished fit.)
void expect_null_values_gain_nothing(const DiagnosisResult& r) {
  const std::map<std::string, double> null_value = {{"force_exponent", 1.0}, {"lubrication_speed", 0.0},
                                                    {"wear_rate", 0.0},      {"zero_offset_n", 0.0},
                                                    {"ringing_damping", 0.3}, {"fluid_removal", 0.0},
                                                    {"sliding_weight", 0.0}};
  const Fit* base = ranked(r, "baseline");
  ASSERT_NE(base, nullptr);
  for (const Fit& f : r.ranking) {
    if (f.label == "baseline" || f.label.find('+') != std::string::npos) continue;
    const FittedValue& v = f.values.front();  // the mechanism's parameter comes first
    const auto null = null_value.find(v.name);
    if (null == null_value.end() || v.value != null->second) continue;
    EXPECT_GE(f.chi2, base->chi2 - 0.5) << f.label << " at its null value fits better than the baseline";
  }
}

// Before and after are scored on the uncertainty replicates, the fits on the fit replicates.
// Where after reads above before, the report's fit line says so and gives the fit's own figures;
// where it does not, the line says nothing of it.
void expect_fit_line_explains_a_rise(const DiagnosisResult& r) {
  const auto line = std::find_if(r.findings.begin(), r.findings.end(),
                                 [](const std::string& f) { return f.rfind("Fit: chi^2", 0) == 0; });
  ASSERT_NE(line, r.findings.end());
  const bool rose = r.after.chi2 > r.before.chi2;
  EXPECT_EQ(line->find("After is above before") != std::string::npos, rose) << *line;
  const auto from = line->find("where it took chi^2 from ");
  EXPECT_EQ(from != std::string::npos, rose) << *line;
  if (from != std::string::npos) {
    // The second figure is the chosen fit's own score.
    std::istringstream figures(line->substr(from + 25));
    double before = 0, after = 0;
    std::string to;
    figures >> before >> to >> after;
    const Fit* chosen = ranked(r, r.best);
    ASSERT_NE(chosen, nullptr);
    EXPECT_NEAR(after, chosen->chi2, 1e-3 * chosen->chi2) << *line;
  }
}

}  // namespace

// The difference of the comparison least likely to be chance.
const Difference& strongest(const Comparison& c) {
  return *std::min_element(c.differences.begin(), c.differences.end(),
                           [](const Difference& a, const Difference& b) { return a.p < b.p; });
}

// A named mechanism: concealed (the headline force matches), found first, its strength (departure
// from the null value) within `tolerance`; the strongest difference before the fit is in an
// observable whose name starts with `moved` (where the mechanism acts), and the fit shrinks it
// and leaves no more located differences than there were.
void expect_found(const DiagnosisResult& r, const GeneratedTruth& hidden, const std::string& mechanism,
                  const std::string& parameter, double null_value, double truth, double tolerance,
                  const std::string& moved) {
  // Printed on success too: how far above the evidence level a pass was is what shows a marginal test.
  std::cout << mechanism << ": " << ranking_summary(r) << '\n';
  EXPECT_TRUE(hidden.concealed);
  EXPECT_NEAR(hidden.headline_force, hidden.headline_force_baseline, 0.02 * hidden.headline_force_baseline);
  const Difference& before = strongest(r.before);
  EXPECT_EQ(before.real.name.rfind(moved, 0), 0u) << before.real.key();
  for (const Difference& after : r.after.differences)
    if (after.real.key() == before.real.key()) EXPECT_LT(std::abs(after.z), std::abs(before.z)) << after.real.key();
  EXPECT_EQ(r.best, mechanism) << ranking_summary(r);
  expect_null_values_gain_nothing(r);
  expect_fit_line_explains_a_rise(r);
  EXPECT_NEAR(fitted(r, parameter).value - null_value, truth - null_value, tolerance * std::abs(truth - null_value));
  EXPECT_LE(r.after.significant, r.before.significant);
  EXPECT_LT(r.after.chi2, r.before.chi2);
  // What a perfect simulation would see of it is above what naming it takes, and so is what the
  // tool sees through its own uncertainty, which only adds to the recordings'.
  const double needed = reduced().config.rank.evidence_bic + std::log(r.before.differences.size());
  EXPECT_GT(hidden.signal_chi2, needed);
  EXPECT_GT(hidden.tool_signal_chi2, needed);
  EXPECT_LT(hidden.tool_signal_chi2, hidden.signal_chi2);
}

// The tolerances are what the DEM realisation leaves on the reduced machine. Over five sets of DEM
// seeds for the truth (100, 200, 300, 400, 11; the tool's 1-3) the exponent came out 1.47-1.60 for
// 1.6 (delta BIC 68-115) and the offset -0.109 to -0.177 N for -0.15 N (delta BIC 81-107): the
// realisation is the largest uncertainty of three 0.4 s runs, larger than the fit's own. Since
// every run starts from its saved fill (the run that poured one used to go on from its pour), the
// three runs' realisation made the null case name ringing (delta BIC 11.3 against the evidence
// level of 10) and put the offset at -0.207 N; with four runs per setting for the tool and the
// truth the null case locates nothing and the offset is -0.177 N.
// bench_diagnose.py checks the 25 % of issue 5 on the longer runs of the bench machine.
TEST(BlindDiagnosis, ConcealedHertzContactIsFound) {
  GeneratedTruth hidden;
  const DiagnosisResult r = blind_case("hertz", {{{"hertz", 1.6}}}, hidden);
  // A stiffening law shortens the strong pulses. In these short runs no single observable differs
  // beyond chance once the recordings' six windows and the four DEM runs are read with their degrees
  // of freedom (the strongest, z = 4.1 with 4.4, p adjusted 0.3): the pattern over all of them names it.
  expect_found(r, hidden, "hertz", "force_exponent", 1.0, 1.6, 0.3, "impulse_over_peak");
}

TEST(BlindDiagnosis, ConcealedZeroOffsetOfTheInstrumentIsFound) {
  GeneratedTruth hidden;
  const DiagnosisResult r = blind_case("offset", {{{"zero_offset", -0.15}}}, hidden);
  // An offset shifts where each pulse crosses the threshold: the pulse shapes, at z = 18 in these runs.
  expect_found(r, hidden, "zero_offset", "zero_offset_n", 0.0, -0.15, 0.4, "impulse_over_peak");
  EXPECT_GT(r.before.significant, 0) << "nothing located";
  EXPECT_LT(r.after.significant, r.before.significant);
  // -0.15 N lies well inside the range searched (-0.25 to 0.25 N): an estimate, not the range's limit.
  const FittedValue offset = fitted(r, "zero_offset_n");
  EXPECT_EQ(offset.at_end, "") << "the offset was reported at the " << offset.at_end << " end of its range";
  EXPECT_GT(offset.error, 0.0);
  EXPECT_LT(offset.error, 0.1);
  // The error from the recordings' noise alone missed the truth by up to 3.5 of itself on other
  // DEM seeds; with the spread over the DEM runs (a jackknife over the four) the truth lies
  // within three combined errors.
  std::cout << "zero offset: " << offset.value << " +- " << offset.error << " (recordings) +- " << offset.dem_error
            << " (DEM runs)\n";
  EXPECT_GT(offset.dem_error, 0.0);
  EXPECT_LT(offset.dem_error, 0.1);
  EXPECT_LT(std::abs(offset.value + 0.15), 3.0 * std::hypot(offset.error, offset.dem_error));
}

// The same concealed offset, with the tool searching offsets only within +-0.05 N and without
// ringing (which, with an offset inside that range, fits the rest: measured, delta BIC 169): the
// best fit presses against the range's end, which is the range's limit, not a measurement. The
// tool says so and names nothing.
TEST(BlindDiagnosis, AFitPinnedToAnEndOfItsRangeIsNotNamed) {
  GeneratedTruth hidden;
  const DiagnosisResult r = blind_case("offset_beyond_range", {{{"zero_offset", -0.15}}}, hidden, [](DiagnoseConfig& tool) {
    tool.mechanisms.erase(std::remove_if(tool.mechanisms.begin(), tool.mechanisms.end(),
                                         [](const Mechanism& m) { return m.name == "ringing"; }),
                          tool.mechanisms.end());
    for (Mechanism& m : tool.mechanisms)
      if (m.name == "zero_offset") m.parameters.front().lo = -0.05, m.parameters.front().hi = 0.05;
  });
  std::cout << "offset beyond the range: best " << r.best << "; " << ranking_summary(r) << '\n';
  for (const Fit& f : r.ranking)
    for (const FittedValue& v : f.values) std::cout << "  " << f.label << ": " << v.name << " = " << v.value << " " << v.at_end << '\n';
  const Fit* offset = ranked(r, "zero_offset");
  ASSERT_NE(offset, nullptr);
  ASSERT_EQ(offset->values.front().name, "zero_offset_n");
  EXPECT_EQ(offset->values.front().value, -0.05);
  EXPECT_EQ(offset->values.front().at_end, "lower");
  ASSERT_GE(offset->delta_bic, reduced().config.rank.evidence_bic) << "the pinned offset must be worth naming but for its range";
  EXPECT_EQ(r.best, "baseline");
  const auto said = [&](const std::string& start, const std::string& part) {
    return std::any_of(r.findings.begin(), r.findings.end(), [&](const std::string& f) {
      return f.rfind(start, 0) == 0 && f.find(part) != std::string::npos;
    });
  };
  EXPECT_TRUE(said("zero_offset: BIC better", "the lower end of its physical range"));
  EXPECT_TRUE(said("No mechanism of the library explains the data within its physical range", ""));
}

// The signal is what the effect leaves once f_k and the roughness coefficient are refitted, as the
// tool refits them, so the concealment's retuning of them is not counted as signal. Media wear at
// 5 %/h makes the concealment raise f_k by about half, which shortens every impact by a fifth;
// left unconcealed (a tolerance that takes the bisections' first guesses: f_k as it is, the
// roughness coefficient at 1.25, which the refit takes back as well) the wear must show about the
// same signal.
TEST(Generator, TheSignalDoesNotCountTheConcealment) {
  ReducedCase& c = reduced();
  const ForwardModel truth_model = truth_machine(c);
  const TruthSpec wear = {{{"media_wear", 0.05}}};
  const GeneratedTruth concealed =
      generate_recordings(truth_model, c.config, c.settings, wear, c.sensor, (c.dir / "wear_concealed").string(), 7);
  DiagnoseConfig open_config = c.config;
  open_config.generator.conceal_tolerance = 1.0;
  const GeneratedTruth open =
      generate_recordings(truth_model, open_config, c.settings, wear, c.sensor, (c.dir / "wear_open").string(), 7);
  std::cout << "media wear 0.05/h: signal " << concealed.signal_chi2 << " concealed (stiffness scale "
            << concealed.params.stiffness_scale << "), " << open.signal_chi2 << " not (" << open.params.stiffness_scale
            << ")\n";
  ASSERT_GT(std::abs(std::log(concealed.params.stiffness_scale)), std::log(1.2)) << "no retuning to count";
  EXPECT_EQ(open.params.stiffness_scale, 1.0);
  // Not the same truth (one has f_k a third higher again), so not the same signal: within a factor
  // of 2 (measured 36 and 28; 44 and 26 on the DEM realisation after the workpieces' drop stopped
  // resetting the bed's contact springs). Counting the retuning, the concealed one showed thousands.
  EXPECT_LT(concealed.signal_chi2, 2.0 * open.signal_chi2);
  EXPECT_GT(concealed.signal_chi2, open.signal_chi2 / 2.0);
  // And small: what the wear leaves (measured 36), not what the retuning of f_k would add (the
  // bench's wear of 1 %/h, with f_k retuned by 10 %, read 234 when the retuning counted).
  EXPECT_LT(concealed.signal_chi2, 100.0);
}

TEST(BlindDiagnosis, NullCaseNamesNoMechanism) {
  GeneratedTruth hidden;
  const DiagnosisResult r = blind_case("null", {}, hidden);
  EXPECT_EQ(r.best, "baseline");
  EXPECT_EQ(hidden.signal_chi2, 0.0) << "no effect, yet a signal";
  EXPECT_EQ(hidden.tool_signal_chi2, 0.0) << "no effect, yet a signal through the tool's uncertainty";
  expect_null_values_gain_nothing(r);
  expect_fit_line_explains_a_rise(r);
  // Three 0.4 s runs leave few face contacts: where no dRa interval is compared, the roughness-only
  // mechanisms are listed as untested, not ranked behind the baseline as if the data had spoken
  // against them; where one is, they are ranked.
  const auto compared = std::count_if(r.before.differences.begin(), r.before.differences.end(),
                                      [](const Difference& d) { return d.real.part == "roughness"; });
  std::cout << "null case: " << compared << " dRa intervals compared; " << ranking_summary(r) << '\n';
  for (const std::string m : {"fluid_abrasion", "sliding_work"}) {
    const bool listed = std::find(r.untested.begin(), r.untested.end(), m) != r.untested.end();
    const bool ranked = std::any_of(r.ranking.begin(), r.ranking.end(), [&](const Fit& f) { return f.label == m; });
    EXPECT_EQ(listed, compared == 0) << m;
    EXPECT_NE(listed, ranked) << m;
  }
  EXPECT_EQ(std::find(r.untested.begin(), r.untested.end(), "hertz"), r.untested.end());
  // Nothing named: the baseline's ordinary parameters are the answer, with their spread over the
  // DEM runs (they have no curvature error).
  EXPECT_GT(fitted(r, "stiffness_scale").dem_error, 0.0);
}

// With no dRa interval compared (every interval needs more face contacts than any run gives), the
// roughness-only mechanisms can be neither shown nor ruled out: listed as untested, not fitted.
TEST(BlindDiagnosis, MechanismsActingOnlyOnAnUncomparedPartAreListedNotRanked) {
  GeneratedTruth hidden;
  // No interval has enough contacts, and none counts as beyond the media's reach either.
  const DiagnosisResult r = blind_case("null_uncompared", {}, hidden, [](DiagnoseConfig& tool) {
    tool.forward.analysis.min_face_contacts = 1e9;
    tool.forward.analysis.min_reach_contacts = 1e9;
  });
  EXPECT_TRUE(std::none_of(r.before.differences.begin(), r.before.differences.end(),
                           [](const Difference& d) { return d.real.part == "roughness"; }));
  EXPECT_EQ(r.untested, (std::vector<std::string>{"fluid_abrasion", "sliding_work"}));
  for (const Fit& f : r.ranking) {
    EXPECT_EQ(f.label.find("fluid_abrasion"), std::string::npos) << f.label;
    EXPECT_EQ(f.label.find("sliding_work"), std::string::npos) << f.label;
    for (const FittedValue& v : f.values) EXPECT_NE(v.name, "coefficient_scale") << f.label;
  }
  EXPECT_TRUE(std::any_of(r.ranking.begin(), r.ranking.end(), [](const Fit& f) { return f.label == "hertz"; }));
}

// ---- Flow candidates: DEM runs of their own -----------------------------------------------------

namespace {

// A stand-in for the reduced machine's DEM runs with rolling resistance mu_r: the sensor's impacts
// of four 1 s runs (approach speeds spread about 0.15 m/s), each slower by a factor 1 - mu_r and
// fewer by 1 - 3 mu_r, as a bulk slowed by rolling resistance would circulate and strike (the
// real DEM's effect is what the bench measures; here the surrogate and its confirmation are
// tested on a known one).
SettingRuns slowed_runs(double mu_r, int first_seed = 100) {
  SettingRuns runs;
  for (int r = 0; r < 4; ++r) {
    ContactPopulation p = one_second_on_a_20mm_face();
    p.setting = "RS 11 G 140";
    p.sensor.clear();
    p.contact_body_rate = 60 * (1 - 3 * mu_r);
    vf::dem::Random random(first_seed + r);
    for (int i = 0; i < 600; ++i)
      p.sensor.push_back(sphere_impact(0.15 * std::exp(0.5 * random.normal()) * (1 - mu_r)));
    runs.push_back(p);
  }
  return runs;
}

}  // namespace

// The report says when DEM runs of a setting lost bodies over the bowl's wall, and only then.
TEST(Diagnosis, TheFindingsSayWhenDemRunsLostBodies) {
  const DiagnoseConfig c = load_diagnose_config(kRoot + "/config/diagnose.yaml", {"diagnose.replay.window_s=2"});
  const auto sensor = vf::sensor::load_sensor_config(c.sensor_config);
  const auto predictor = vf::predict::load_predictor_config(c.predictor_config);
  const std::vector<SettingPlan> plans = generator_plans({{"RS 11 G 140", "RS 11 G", 140, {}}}, c, sensor, 0.02);
  std::vector<SettingRuns> runs = {slowed_runs(0.0)};
  for (ContactPopulation& p : runs[0]) p.bodies_lost = 0;
  const ForwardModel kept(runs, plans, sensor, predictor, c.forward);
  runs[0][1].bodies_lost = 1;
  const ForwardModel losing(runs, plans, sensor, predictor, c.forward);
  const std::vector<SettingData> real = kept.simulate(kept.baseline(), 1, true, false, 5);
  auto says_lost = [](const DiagnosisResult& r) {
    return std::count_if(r.findings.begin(), r.findings.end(), [](const std::string& f) {
      return f.rfind("RS 11 G 140: 1 of the 4 DEM runs lost bodies over the bowl's wall", 0) == 0;
    });
  };
  EXPECT_EQ(says_lost(diagnose(kept, real, c, 1, nullptr, false)), 0);
  EXPECT_EQ(says_lost(diagnose(losing, real, c, 1, nullptr, false)), 1);
}

// Recordings of a machine with rolling resistance (mu_r = 0.065, concealed by f_k; or as
// `hidden_truth` says, its machine slowed by the rolling resistance there, if any), diagnosed blind
// with rolling resistance and Hertz in the library (or `library`). The flow candidate's DEM runs are the test's
// slowed populations (by machine_mu_r(mu_r) for the machine asked for at mu_r); the baseline's
// other realisations (k = 1, 2) are slowed by other_mu_r(k) on seeds of their own. The first run of
// each lost other_lost(k) bodies over the bowl's wall, that of
// the flow candidate's at mu_r lost_at(mu_r). `made` gets the values of mu_r.
namespace {

struct RollingCase {
  DiagnoseConfig config;
  DiagnosisResult result;
  std::vector<double> made;
  int dem_sets = 0;
  std::size_t rolling_values = 0;
  DiagnosisResult without_dem;  // the same, with fluid drag too, and no way to make DEM runs
};

RollingCase diagnose_rolling(const std::string& name, const std::function<double(int)>& other_mu_r,
                             const std::function<int(int)>& other_lost = [](int) { return 0; },
                             const std::function<int(double)>& lost_at = [](double) { return 0; },
                             const TruthSpec& hidden_truth = {{{"rolling_resistance", 0.065}}},
                             const std::vector<std::string>& library = {"rolling_resistance", "hertz"},
                             const std::function<double(double)>& machine_mu_r = [](double mu_r) { return mu_r; }) {
  const fs::path dir = fs::temp_directory_path() / ("vf_flow_" + name + std::to_string(::getpid()));
  RollingCase out;
  const DiagnoseConfig c = load_diagnose_config(kRoot + "/config/diagnose.yaml",
                                                {"diagnose.replay.window_s=2", "diagnose.rank.fit_replicates=4",
                                                 "diagnose.population.runs=4", "diagnose.rank.uncertainty_replicates=8",
                                                 "diagnose.rank.dem_spread=false"});
  out.config = c;
  const auto sensor = vf::sensor::load_sensor_config(c.sensor_config);
  const auto predictor = vf::predict::load_predictor_config(c.predictor_config);
  const std::vector<RecordedSetting> settings = {{"RS 11 G 140", "RS 11 G", 140, {}}};
  const std::vector<SettingPlan> plans = generator_plans(settings, c, sensor, 0.02);
  double truth_mu_r = 0.0;  // the recordings' machine: slowed as the hidden truth's rolling resistance says
  for (const auto& [mechanism, value] : hidden_truth.mechanisms)
    if (mechanism == "rolling_resistance") truth_mu_r = value;
  const ForwardModel truth({slowed_runs(truth_mu_r)}, plans, sensor, predictor, c.forward);
  const ForwardModel truth_baseline({slowed_runs(0.0)}, plans, sensor, predictor, c.forward);
  const GeneratedTruth hidden =
      generate_recordings(truth, c, settings, hidden_truth, sensor, dir.string(), 3, &truth_baseline);
  EXPECT_TRUE(hidden.concealed) << "peak force " << hidden.headline_force << " N against " << hidden.headline_force_baseline
                                << ", dRa " << hidden.headline_dra << " against " << hidden.headline_dra_baseline;
  const Recordings rec = read_recordings((dir / "recordings.yaml").string());
  const auto real = load_recordings(rec, sensor);

  const ForwardModel tool({slowed_runs(0.0)}, plans_of(rec), sensor, predictor, c.forward);
  FlowModels flow(
      tool,
      [&](const Mechanism& m, double value) {
        out.made.push_back(value);
        EXPECT_EQ(m.name, "rolling_resistance");
        SettingRuns runs = slowed_runs(machine_mu_r(value));
        runs[0].bodies_lost = lost_at(value);
        return std::make_unique<ForwardModel>(std::vector<SettingRuns>{runs}, plans_of(rec), sensor, predictor, c.forward);
      },
      [&](int k) {
        SettingRuns runs = slowed_runs(other_mu_r(k), 100 + 10 * k);
        runs[0].bodies_lost = other_lost(k);
        return std::make_unique<ForwardModel>(std::vector<SettingRuns>{runs}, plans_of(rec), sensor, predictor, c.forward);
      },
      2);
  DiagnoseConfig only_rolling = c;
  only_rolling.mechanisms.clear();
  for (const std::string& m : library) only_rolling.mechanisms.push_back(find_mechanism(c.mechanisms, m));
  out.result = diagnose(tool, real, only_rolling, 1, nullptr, true, &flow);
  std::cout << name << ": " << ranking_summary(out.result) << '\n';
  out.dem_sets = flow.dem_sets();
  out.rolling_values = flow.values(find_mechanism(c.mechanisms, "rolling_resistance")).size();
  only_rolling.mechanisms.push_back(find_mechanism(c.mechanisms, "fluid_drag"));
  out.without_dem = diagnose(tool, real, only_rolling, 1);
  fs::remove_all(dir);
  return out;
}

}  // namespace

// The baseline cannot match the recordings, the flow candidate's surrogate (DEM runs at 0, 0.05 and
// 0.1, interpolated) finds the value, and the value it wins at gets DEM runs of its own, on which it
// is scored against the baseline's machine on its own seeds and on two other sets.
// Without a way to make DEM runs the flow candidates are listed as not fitted.
TEST(FlowCandidates, AreFittedOnDemRunsAtTheirValue) {
  const RollingCase k = diagnose_rolling("rolling", [](int) { return 0.0; });
  const DiagnosisResult& r = k.result;
  EXPECT_GT(r.before.significant, 0) << "nothing located";
  ASSERT_EQ(r.best, "rolling_resistance") << ranking_summary(r);
  const FittedValue mu = fitted(r, "rolling_friction");
  std::cout << "rolling_friction = " << mu.value << " +- " << mu.error << " for 0.065\n";
  // Between the DEM grid's 0.05 and 0.1, and off the search's coarse grid (steps of 0.025): the
  // interpolation found it, not the nearest value with DEM runs.
  EXPECT_NEAR(mu.value, 0.065, 0.01);
  // The grid's two values, then the fitted one: three sets of DEM runs, and no more.
  ASSERT_EQ(k.made.size(), 3u);
  EXPECT_EQ(k.made[0], 0.05);
  EXPECT_EQ(k.made[1], 0.1);
  EXPECT_EQ(k.made[2], mu.value);
  EXPECT_EQ(k.rolling_values, 4u);
  ASSERT_NE(ranked(r, r.best), nullptr);
  const Fit& chosen = *ranked(r, r.best);
  EXPECT_GE(chosen.surrogate_chi2, 0.0) << "not scored on the DEM runs at its value";
  // ... and against the best of the baseline's realisations: its own and two on other seeds.
  ASSERT_EQ(chosen.reference, "baseline");
  ASSERT_EQ(chosen.reference_chi2.size(), 3u);
  ASSERT_NE(ranked(r, "baseline"), nullptr);
  const Fit& base = *ranked(r, "baseline");
  EXPECT_EQ(chosen.reference_chi2[0], base.chi2);
  const auto [best_baseline, worst_baseline] = std::minmax_element(chosen.reference_chi2.begin(), chosen.reference_chi2.end());
  EXPECT_NEAR(chosen.delta_bic, *best_baseline + (base.bic - base.chi2) - chosen.bic, 1e-9);
  EXPECT_EQ(chosen.reference_gain, chosen.delta_bic) << "a flow mechanism alone is weighed against the baseline";
  EXPECT_NEAR(chosen.reference_range, *worst_baseline - *best_baseline, 1e-9);
  EXPECT_EQ(k.dem_sets, 5);
  EXPECT_TRUE(chosen.screened) << "run on the DEM without being weighed on its interpolation first";
  EXPECT_LT(r.after.chi2, 0.2 * r.before.chi2);
  EXPECT_LT(r.after.significant, r.before.significant);
  EXPECT_LT(mu.dem_error, 0.0) << "a flow value has no spread over the DEM runs";
  EXPECT_TRUE(std::any_of(r.findings.begin(), r.findings.end(), [](const std::string& f) {
    return f.find("The errors of its values are the recordings' alone") != std::string::npos;
  })) << "the report does not say what the value's error leaves out";

  // No DEM runs to be had: the flow candidates are not fitted, and the report says so.
  EXPECT_EQ(k.without_dem.not_run, (std::vector<std::string>{"rolling_resistance", "fluid_drag"}));
  for (const Fit& f : k.without_dem.ranking) EXPECT_EQ(f.label.find("rolling"), std::string::npos) << f.label;
}

// The same recordings, but one of the baseline's other DEM realisations (k = 1) came out far from
// the others (here slowed the other way; a run of it lost bodies over the wall, as did one of the
// candidate's at 0.1): the candidate still beats the best of them by far more than the evidence
// level, but not by that plus how much the baseline's realisations differ among themselves, so its
// own one realisation may be that lucky. It is not named, and the report says why, and which of
// the DEM runs made for it lost bodies.
TEST(FlowCandidates, AreNotNamedWithinTheBaselinesSpreadOverItsRealisations) {
  const RollingCase k = diagnose_rolling(
      "spread", [](int i) { return i == 1 ? -0.2 : 0.0; }, [](int i) { return i == 1 ? 3 : 0; },
      [](double mu_r) { return std::abs(mu_r - 0.1) < 1e-12 ? 2 : 0; });
  const DiagnosisResult& r = k.result;
  ASSERT_NE(ranked(r, "rolling_resistance"), nullptr);
  const Fit& rolling = *ranked(r, "rolling_resistance");
  ASSERT_GE(rolling.surrogate_chi2, 0.0) << "not confirmed on DEM runs";
  EXPECT_TRUE(rolling.screened);
  EXPECT_GT(rolling.delta_bic, 5 * k.config.rank.evidence_bic) << "beats the best baseline realisation by too little to show the rule";
  EXPECT_LT(rolling.reference_gain, k.config.rank.evidence_bic + rolling.reference_range);
  ASSERT_EQ(rolling.reference_chi2.size(), 3u);
  EXPECT_NEAR(rolling.reference_range, rolling.reference_chi2[1] - std::min(rolling.reference_chi2[0], rolling.reference_chi2[2]), 1e-9)
      << "the far realisation is the worst";
  EXPECT_EQ(r.best, "baseline") << ranking_summary(r);
  EXPECT_EQ(std::count_if(r.findings.begin(), r.findings.end(), [](const std::string& f) {
              return f.rfind("rolling_resistance: on DEM runs at its fitted value", 0) == 0 && f.find("plus their range") != std::string::npos;
            }),
            1);
  // What the baseline leaves (the rolling resistance of the recordings) stands on every realisation.
  EXPECT_EQ(std::count_if(r.findings.begin(), r.findings.end(), [](const std::string& f) {
              return f.find("remain after the fit, on the tool's DEM runs and on each of the baseline machine's 2 other sets "
                            "of DEM seeds that compares them: the library lacks what explains them") != std::string::npos;
            }),
            1);
  std::vector<std::string> lost;
  std::copy_if(r.findings.begin(), r.findings.end(), std::back_inserter(lost),
               [](const std::string& f) { return f.find("DEM runs lost bodies") != std::string::npos; });
  ASSERT_EQ(lost.size(), 2u);
  EXPECT_EQ(lost[0].rfind("RS 11 G 140 (rolling_resistance = 0.1, a flow candidate's DEM runs): 1 of the 4 DEM runs lost bodies over the bowl's wall (2 in all", 0), 0u)
      << lost[0];
  EXPECT_EQ(lost[1].rfind("RS 11 G 140 (the baseline on its other DEM seeds, set 1): 1 of the 4 DEM runs lost bodies over the bowl's wall (3 in all", 0), 0u)
      << lost[1];
}

// One of the baseline machine's other DEM realisations (k = 2) happens to be slowed as the
// recordings' machine is: the rolling candidate does not beat that realisation by the evidence
// level even on its interpolation, and of what the baseline leaves on the tool's own runs that realisation takes the
// contact rate and more away: those differences are not put down to physics the library lacks,
// but to what another realisation can do.
namespace {
// The report.json that write_report writes for r.
std::string report_json(const DiagnosisResult& r) {
  const fs::path dir = fs::temp_directory_path() / ("vf_report_json" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_report(r, dir.string());
  std::ifstream in(dir / "report.json");
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove_all(dir);
  return json;
}

const RollingCase& lucky_case() {
  static const RollingCase k = diagnose_rolling("lucky", [](int i) { return i == 2 ? 0.065 : 0.0; });
  return k;
}
}  // namespace

TEST(Diagnosis, ResidualsThatAnotherDemRealisationTakesAwayAreNotPutDownToTheLibrary) {
  const RollingCase& k = lucky_case();
  const DiagnosisResult& r = k.result;
  ASSERT_EQ(r.best, "baseline") << ranking_summary(r);
  ASSERT_GT(r.after.significant, 0) << "nothing left after the fit to look at";
  // The count a finding starts with, of the findings that hold `text` (0 where none does).
  const auto count_in = [&](const std::string& text) {
    for (const std::string& f : r.findings)
      if (f.find(text) != std::string::npos) return std::stoi(f.substr(f.find_first_not_of(" -")));
    return 0;
  };
  const int chance = count_in("remain after the fit on the tool's DEM runs, but not on every one of the baseline "
                              "machine's 2 other sets of DEM seeds");
  const int lacking = count_in("the library lacks what explains them");
  EXPECT_GT(chance, 0);
  EXPECT_EQ(chance + lacking, r.after.significant);
  // The contact rate is what the slowing changes most (60 (1 - 3 mu_r) per second): gone on the
  // realisation slowed as the recordings' machine is.
  const auto taken_away = [&](const std::string& name) {
    return std::any_of(r.findings.begin(), r.findings.end(), [&](const std::string& f) {
      return f.find(": " + name + " recorded") != std::string::npos && f.find("; z on the other seeds ") != std::string::npos;
    });
  };
  EXPECT_TRUE(taken_away("event_rate")) << "the contact rate is not among what another realisation takes away";
  EXPECT_EQ(std::count_if(r.findings.begin(), r.findings.end(),
                          [](const std::string& f) { return f.find("; z on the other seeds ") != std::string::npos; }),
            r.after.significant)
      << "each with its z on the other realisations";
  for (const Difference& d : r.after.differences) {
    const auto z = r.z_other_dem_seeds.find(d.real.key());
    ASSERT_NE(z, r.z_other_dem_seeds.end()) << d.real.key();
    EXPECT_EQ(z->second.size(), 2u) << d.real.key();
  }
  const std::vector<double>& z_rate = r.z_other_dem_seeds.at("RS 11 G 140|event_rate");
  EXPECT_LT(std::abs(z_rate[1]), k.config.replication_z);
}

// The same case: the candidate's interpolation fits the recordings, but so does the baseline's
// realisation that happens to be slowed as they are, so the candidate does not beat the best of
// them by the evidence level even on its interpolation. It gets no DEM runs at its value, is not
// named, and the report says why.
TEST(FlowCandidates, AreNotRunWhereTheirInterpolationDoesNotBeatTheBaselinesBestRealisation) {
  const RollingCase& k = lucky_case();
  const DiagnosisResult& r = k.result;
  ASSERT_NE(ranked(r, "rolling_resistance"), nullptr);
  const Fit& rolling = *ranked(r, "rolling_resistance");
  ASSERT_TRUE(rolling.screened) << ranking_summary(r);
  EXPECT_GE(rolling.delta_bic, 5 * k.config.rank.evidence_bic) << "the interpolation beats the baseline's own runs by too little to show the screen";
  EXPECT_LT(rolling.reference_gain, k.config.rank.evidence_bic);
  EXPECT_FALSE(survives_confirmation(rolling, k.config.rank.evidence_bic));
  EXPECT_LT(rolling.surrogate_chi2, 0.0) << "scored on DEM runs at its value";
  EXPECT_EQ(k.made, (std::vector<double>{0.05, 0.1})) << "DEM runs made at its fitted value";
  EXPECT_EQ(k.dem_sets, 4) << "the grid's two values and the baseline's two other sets of seeds";
  EXPECT_EQ(std::count_if(r.findings.begin(), r.findings.end(), [](const std::string& f) {
              return f.rfind("rolling_resistance: on the interpolation between its DEM runs chi^2", 0) == 0 &&
                     f.find("short of the evidence level 10: not run at its fitted value, not named") != std::string::npos;
            }),
            1);
  // The report says what would decide it: more or longer DEM runs, not other recordings.
  const std::string undecided = undecided_finding(r);
  EXPECT_NE(undecided.find("rolling_resistance"), std::string::npos) << undecided;
  EXPECT_NE(undecided.find("Each realisation is " + std::to_string(k.config.population_runs) + " DEM runs per setting"),
            std::string::npos)
      << undecided;
  // report.json marks it, with the reference it was weighed against, and no interpolated score of a confirmation.
  const std::string json = report_json(r);
  EXPECT_NE(json.find("\"screened\": true, \"reference\": \"baseline\", \"reference_gain\": "), std::string::npos);
  EXPECT_EQ(json.find("interpolated_chi2"), std::string::npos);
}

// The baseline's realisations agree among themselves and the candidate's interpolation beats them
// by far, so it is run on the DEM at its fitted value; but there (as if that realisation showed
// nothing of the slowing) it fits no better than the baseline. It is not named, and the report
// says so on the DEM runs' figures.
TEST(FlowCandidates, AreNotNamedWhereTheirDemRunsShowLessThanTheirInterpolation) {
  const RollingCase k = diagnose_rolling(
      "unlike", [](int) { return 0.0; }, [](int) { return 0; }, [](double) { return 0; }, {{{"rolling_resistance", 0.065}}},
      {"rolling_resistance", "hertz"}, [](double mu_r) { return mu_r == 0.05 || mu_r == 0.1 ? mu_r : 0.0; });
  const DiagnosisResult& r = k.result;
  ASSERT_NE(ranked(r, "rolling_resistance"), nullptr);
  const Fit& rolling = *ranked(r, "rolling_resistance");
  ASSERT_TRUE(rolling.screened);
  ASSERT_GE(rolling.surrogate_chi2, 0.0) << "not run on the DEM at its value: " << ranking_summary(r);
  EXPECT_EQ(k.made.size(), 3u);
  EXPECT_GT(rolling.chi2, rolling.surrogate_chi2 + 5 * k.config.rank.evidence_bic) << "the DEM runs at its value fit nearly as well";
  EXPECT_FALSE(survives_confirmation(rolling, k.config.rank.evidence_bic));
  EXPECT_EQ(r.best, "baseline") << ranking_summary(r);
  EXPECT_EQ(std::count_if(r.findings.begin(), r.findings.end(), [](const std::string& f) {
              return f.rfind("rolling_resistance: on DEM runs at its fitted value", 0) == 0 && f.find("plus their range") != std::string::npos;
            }),
            1);
  // Its own DEM runs showed nothing: the recordings decided against it, not the DEM stage's chance.
  EXPECT_EQ(undecided_finding(r), "");
}

// Without a flow candidate in the library nothing is confirmed, so the check of what remains is
// the first to ask for the baseline machine's other realisations: the report still says which of
// their DEM runs lost bodies.
TEST(Diagnosis, TheOtherRealisationsTheResidualCheckMadeSayWhatTheirRunsLost) {
  const RollingCase k = diagnose_rolling("hertz only", [](int) { return 0.0; }, [](int i) { return i == 2 ? 1 : 0; },
                                         [](double) { return 0; }, {{{"rolling_resistance", 0.065}}}, {"hertz"});
  const DiagnosisResult& r = k.result;
  ASSERT_GT(r.after.significant, 0);
  EXPECT_EQ(k.dem_sets, 2) << "the two other realisations, and nothing else";
  EXPECT_EQ(std::count_if(r.findings.begin(), r.findings.end(), [](const std::string& f) {
              return f.rfind("RS 11 G 140 (the baseline on its other DEM seeds, set 2): 1 of the 4 DEM runs lost bodies", 0) == 0;
            }),
            1);
  EXPECT_FALSE(r.z_other_dem_seeds.empty());
}

// The rule of what remains, on made-up differences: z on the tool's runs, then on each of two other
// realisations (NaN: not compared there).
TEST(Diagnosis, ADifferenceLeftAfterTheFitStandsOnlyWhereEveryOtherRealisationReproducesIt) {
  Comparison after;
  std::map<std::string, std::vector<double>> z_other;
  const auto add = [&](const std::string& name, double z, std::vector<double> elsewhere) {
    Difference d;
    d.real.setting = "RS 11 G 140", d.real.name = name, d.real.part = "force";
    d.z = z, d.significant = true;
    after.differences.push_back(d);
    ++after.significant;
    if (!elsewhere.empty()) z_other[d.real.key()] = elsewhere;
  };
  add("reproduced", -5.0, {-2.5, -3.0});
  add("at_the_level", 4.0, {2.0, 2.0});
  add("flipped", 5.0, {4.0, -4.0});
  add("weaker_elsewhere", -6.0, {-4.0, -1.9});
  add("one_compares", 4.0, {NAN, 2.5});
  add("none_compares", 4.0, {});
  const std::vector<std::string> f = residual_findings(after, z_other, 2, 2.0);
  const auto header = std::find_if(f.begin(), f.end(), [](const std::string& s) { return s.find("DEM stage's chance") != std::string::npos; });
  ASSERT_NE(header, f.end());
  const auto listed_before_chance = [&](const std::string& name) {
    const auto line = std::find_if(f.begin(), f.end(), [&](const std::string& s) { return s.find(": " + name + " recorded") != std::string::npos; });
    EXPECT_NE(line, f.end()) << name;
    return line < header;
  };
  EXPECT_TRUE(listed_before_chance("reproduced"));
  EXPECT_TRUE(listed_before_chance("at_the_level"));
  EXPECT_FALSE(listed_before_chance("flipped")) << "the other way on one realisation";
  EXPECT_FALSE(listed_before_chance("weaker_elsewhere"));
  EXPECT_TRUE(listed_before_chance("one_compares"));
  EXPECT_TRUE(listed_before_chance("none_compares"));
  EXPECT_EQ(f.front().rfind("4 difference(s) remain after the fit, on the tool's DEM runs and on each of", 0), 0u) << f.front();
  EXPECT_EQ(header->rfind("2 difference(s) remain after the fit on the tool's DEM runs, but not on every one", 0), 0u) << *header;
  EXPECT_NE(std::find_if(f.begin(), f.end(), [](const std::string& s) {
              return s.find("none_compares") != std::string::npos && s.find("z on the other seeds not compared, not compared") != std::string::npos;
            }),
            f.end());
  // Without other realisations: everything is put down to the library, as the tool's runs say.
  const std::vector<std::string> alone = residual_findings(after, {}, 0, 2.0);
  ASSERT_EQ(alone.size(), 7u);
  EXPECT_EQ(alone.front(), "6 difference(s) remain after the fit: the library lacks what explains them:");
}

// Recordings of rolling resistance with Hertzian contacts: the pair is confirmed on DEM runs at
// its rolling value and weighed against Hertz alone, refitted on each of the baseline machine's
// realisations, not against the baseline (which both together beat by far more than Hertz alone
// explains). Its gain over that reference is what names it.
TEST(FlowCandidates, APairIsWeighedAgainstItsOtherMechanismOnTheSameRealisations) {
  const RollingCase k = diagnose_rolling(
      "pair", [](int) { return 0.0; }, [](int) { return 0; }, [](double) { return 0; },
      {{{"rolling_resistance", 0.065}, {"hertz", 1.3}}});  // (at 1.45 this case's 13 observables hardly tell the exponent from f_k: the fit went to 1.6, its range's end)
  const DiagnosisResult& r = k.result;
  const Fit* pair = nullptr;
  for (const Fit& f : r.ranking)
    if (f.mechanisms.size() == 2) pair = &f;
  ASSERT_NE(pair, nullptr) << ranking_summary(r);
  ASSERT_GE(pair->surrogate_chi2, 0.0) << "the pair was not confirmed on DEM runs: " << ranking_summary(r);
  ASSERT_NE(ranked(r, "hertz"), nullptr);
  const Fit& hertz = *ranked(r, "hertz");
  EXPECT_EQ(pair->reference, "hertz");
  ASSERT_EQ(pair->reference_chi2.size(), 3u);
  EXPECT_DOUBLE_EQ(pair->reference_chi2[0], hertz.chi2) << "Hertz on the tool's own DEM runs is Hertz's own fit";
  const auto [best, worst] = std::minmax_element(pair->reference_chi2.begin(), pair->reference_chi2.end());
  EXPECT_NEAR(pair->reference_range, *worst - *best, 1e-9);
  EXPECT_NEAR(pair->reference_gain, *best + (hertz.bic - hertz.chi2) - pair->bic, 1e-9);
  EXPECT_LT(pair->reference_gain, pair->delta_bic) << "against the baseline the pair also gains what Hertz explains";
  EXPECT_TRUE(survives_confirmation(*pair, k.config.rank.evidence_bic));
  EXPECT_EQ(r.best, pair->label) << ranking_summary(r);
  EXPECT_NEAR(fitted(r, "rolling_friction").value, 0.065, 0.01);
  EXPECT_NEAR(fitted(r, "force_exponent").value, 1.3, 0.05);
}

// The rule itself, on figures of the bench (docs/diagnosis_history.md, forty-first and forty-second
// sessions): null 105's rolling resistance, 18.8 ahead of the best baseline realisation with the
// realisations 14.4 apart, is out; concealed fluid drag 0.02 m, 62.3 ahead with them 41.4 apart,
// stays; so does a fit neither screened nor confirmed, however it compares. A pair is weighed by its gain over its
// other mechanism alone, not by its delta BIC against the baseline, however large.
TEST(FlowCandidates, SurviveConfirmationOnlyBeyondTheEvidenceLevelPlusTheReferencesRange) {
  Fit f;
  f.reference_gain = -5.0, f.reference_range = 40.0;
  EXPECT_TRUE(survives_confirmation(f, 10.0));
  f.surrogate_chi2 = 39.5;  // confirmed: the interpolation had said 39.5
  f.reference_gain = 18.8, f.reference_range = 14.4;
  EXPECT_FALSE(survives_confirmation(f, 10.0));
  f.reference_gain = 62.3, f.reference_range = 41.4;
  EXPECT_TRUE(survives_confirmation(f, 10.0));
  f.reference_gain = 12.0, f.reference_range = 2.0;
  EXPECT_TRUE(survives_confirmation(f, 10.0)) << "at the level exactly";
  EXPECT_FALSE(survives_confirmation(f, 10.5));
  f.delta_bic = 14009.0, f.reference_gain = 5.0, f.reference_range = 30.0;  // ringing + rolling resistance
  EXPECT_FALSE(survives_confirmation(f, 10.0));
  // Screened on its interpolation, before any DEM runs: the evidence level over the best
  // realisation, the range left to the DEM runs (forty-fifth session: null 102's rolling
  // resistance, 8.4, is not run; concealed fluid drag 0.02 m, 36.8 with the realisations 43.5
  // apart, is, and won by 60.9 on its DEM runs).
  Fit screened;
  screened.screened = true;
  screened.reference_gain = 8.4, screened.reference_range = 12.8;
  EXPECT_FALSE(survives_confirmation(screened, 10.0));
  screened.reference_gain = 10.0;
  EXPECT_TRUE(survives_confirmation(screened, 10.0)) << "at the level exactly";
  screened.reference_gain = 36.8, screened.reference_range = 43.5;
  EXPECT_TRUE(survives_confirmation(screened, 10.0));
}

// Recordings of a machine faster than the baseline's: rolling resistance can only slow it, and is
// fitted at 0, on the baseline's machine. Confirming that fit makes no DEM runs (the loop in
// diagnose() counts only confirmations that make some: there are three); it is scored on the
// tool's own runs and weighed against the baseline's realisations, and, being the baseline with a
// parameter more, is out of the choice.
TEST(FlowCandidates, FittedAtZeroAreConfirmedOnTheBaselinesOwnRuns) {
  const DiagnoseConfig c = load_diagnose_config(kRoot + "/config/diagnose.yaml",
                                                {"diagnose.replay.window_s=2", "diagnose.rank.fit_replicates=4",
                                                 "diagnose.population.runs=4", "diagnose.rank.uncertainty_replicates=8"});
  const auto sensor = vf::sensor::load_sensor_config(c.sensor_config);
  const auto predictor = vf::predict::load_predictor_config(c.predictor_config);
  const std::vector<SettingPlan> plans = generator_plans({{"RS 11 G 140", "RS 11 G", 140, {}}}, c, sensor, 0.02);
  const ForwardModel faster({slowed_runs(-0.05, 300)}, plans, sensor, predictor, c.forward);
  std::vector<Observable> real;
  for (const SettingData& d : faster.simulate(faster.baseline(), 1, true, false, 5))
    for (const Observable& o : observables(d, faster.settings().analysis)) real.push_back(o);
  const ForwardModel tool({slowed_runs(0.0)}, plans, sensor, predictor, c.forward);
  std::vector<double> made;
  FlowModels flow(
      tool,
      [&](const Mechanism&, double value) {
        made.push_back(value);
        return std::make_unique<ForwardModel>(std::vector<SettingRuns>{slowed_runs(value)}, plans, sensor, predictor,
                                              c.forward);
      },
      [&](int k) {
        return std::make_unique<ForwardModel>(std::vector<SettingRuns>{slowed_runs(0.0, 100 + 10 * k)}, plans, sensor,
                                              predictor, c.forward);
      },
      2);
  Diagnoser d(tool, real, c.rank, 1, nullptr, &flow);
  const Fit baseline = d.fit_baseline();
  Fit rolling = d.fit({&find_mechanism(c.mechanisms, "rolling_resistance")});
  ASSERT_EQ(rolling.params.rolling_friction, 0.0) << "the recordings' machine is not faster than the fit can tell";
  const std::vector<double> grid = made;
  const int sets = flow.dem_sets();
  EXPECT_FALSE(d.confirm(rolling));
  EXPECT_EQ(made, grid) << "DEM runs made at 0";
  EXPECT_EQ(flow.dem_sets(), sets + 2) << "the baseline's two other realisations, to weigh it against";
  EXPECT_GE(rolling.surrogate_chi2, 0.0) << "not marked as scored on DEM runs";
  EXPECT_NEAR(rolling.chi2, baseline.chi2, 0.5) << "at 0 it is the baseline";
  EXPECT_EQ(rolling.reference, "baseline");
  ASSERT_EQ(rolling.reference_chi2.size(), 3u);
  EXPECT_LT(rolling.reference_gain, 0.0);
  EXPECT_FALSE(survives_confirmation(rolling, c.rank.evidence_bic));
}

// The library lacks the rolling resistance of the recordings' machine, and one of the baseline
// machine's other realisations happens to be slowed as that machine is. On the tool's own DEM runs
// lubrication, media wear and others each absorb part of the slowing and beat the baseline by far;
// replayed with their fitted values on the slowed realisation, where the baseline itself fits, none
// beats it by the evidence level, and none is named.
TEST(Diagnosis, AMechanismIsNamedOnlyWhereItBeatsTheBaselineOnEveryDemRealisation) {
  const RollingCase k = diagnose_rolling("not everywhere", [](int i) { return i == 2 ? 0.065 : 0.0; }, [](int) { return 0; },
                                         [](double) { return 0; }, {{{"rolling_resistance", 0.065}}},
                                         {"lubrication", "media_wear", "zero_offset", "ringing", "hertz"});
  const DiagnosisResult& r = k.result;
  const double evidence = k.config.rank.evidence_bic;
  ASSERT_NE(ranked(r, "lubrication"), nullptr);
  const Fit& lubrication = *ranked(r, "lubrication");
  EXPECT_GE(lubrication.delta_bic, 5 * evidence) << "on the tool's own runs it wins by too little to show the rule";
  ASSERT_EQ(lubrication.realisation_chi2.size(), 3u) << "not replayed on the two other realisations";
  EXPECT_DOUBLE_EQ(lubrication.realisation_chi2[0], lubrication.chi2);
  ASSERT_EQ(lubrication.reference_chi2.size(), 3u);
  const Fit& baseline = *ranked(r, "baseline");
  EXPECT_DOUBLE_EQ(lubrication.reference_chi2[0], baseline.chi2);
  EXPECT_LT(lubrication.reference_chi2[2], lubrication.realisation_chi2[2]) << "the slowed realisation fits without it";
  EXPECT_LT(lubrication.realisation_gain, evidence);
  EXPECT_NEAR(lubrication.realisation_gain,
              lubrication.reference_chi2[2] - lubrication.realisation_chi2[2] - (lubrication.bic - lubrication.chi2) +
                  (baseline.bic - baseline.chi2),
              1e-9);
  EXPECT_FALSE(holds_on_realisations(lubrication, evidence));
  EXPECT_EQ(r.best, "baseline") << ranking_summary(r);
  // Each single mechanism past the evidence level was weighed in turn as the choice came to it (none
  // is pinned to a range's end here; a pair may be passed over for a single with less).
  for (const Fit& f : r.ranking)
    if (f.mechanisms.size() == 1 && f.delta_bic >= evidence) EXPECT_FALSE(f.realisation_chi2.empty()) << f.label << " never weighed";
  EXPECT_NE(std::find(r.turned_down.begin(), r.turned_down.end(), "lubrication"), r.turned_down.end());
  EXPECT_EQ(std::count_if(r.findings.begin(), r.findings.end(), [](const std::string& f) {
              return f.rfind("No mechanism of the library explains the data on every DEM realisation of the baseline", 0) == 0;
            }),
            1);
  EXPECT_EQ(std::count_if(r.findings.begin(), r.findings.end(), [](const std::string& f) {
              return f.rfind("lubrication: BIC better than the baseline by", 0) == 0 &&
                     f.find("on one of the baseline machine's other sets of DEM seeds") != std::string::npos &&
                     f.find("short of the evidence level 10: not named") != std::string::npos;
            }),
            1);
  EXPECT_NE(undecided_finding(r).find("lubrication"), std::string::npos) << undecided_finding(r);
  EXPECT_TRUE(k.made.empty()) << "no flow candidate in the library";
}

// A concealed offset of the load cell shows on every realisation of the machine: named, and the
// report gives its replay on the other realisations.
TEST(Diagnosis, AMechanismThatBeatsTheBaselineOnEveryDemRealisationIsNamed) {
  const RollingCase k = diagnose_rolling("everywhere", [](int) { return 0.0; }, [](int) { return 0; }, [](double) { return 0; },
                                         {{{"zero_offset", 0.1}}}, {"rolling_resistance", "zero_offset"});
  const DiagnosisResult& r = k.result;
  ASSERT_EQ(r.best, "zero_offset") << ranking_summary(r);
  const Fit& offset = *ranked(r, "zero_offset");
  ASSERT_EQ(offset.realisation_chi2.size(), 3u);
  EXPECT_GE(offset.realisation_gain, k.config.rank.evidence_bic);
  EXPECT_NEAR(fitted(r, "zero_offset_n").value, 0.1, 0.04);
  EXPECT_EQ(std::count_if(r.findings.begin(), r.findings.end(), [](const std::string& f) {
              return f.rfind("  replayed on the baseline machine's own and 2 other sets of DEM seeds", 0) == 0;
            }),
            1);
  const std::string json = report_json(r);
  EXPECT_NE(json.find("\"realisation_chi2\": ["), std::string::npos);
  EXPECT_NE(json.find("\"realisation_gain\": "), std::string::npos);
  EXPECT_NE(json.find("\"turned_down\": []"), std::string::npos) << "nothing past the evidence level left unnamed";
  EXPECT_EQ(undecided_finding(r), "") << "named, yet the report says the DEM stage decided";
}
