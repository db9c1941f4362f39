// The emulated force sensor (SPEC 7): front end physics (static gain, ringing, ADC), contact
// detection, streaming, the measurement protocol, the SD-card log and the config.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <yaml-cpp/yaml.h>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"
#include "virtual_finishing/sensor/sensor.hpp"

using namespace vf::sensor;
using vf::dem::ConfigError;

namespace {

constexpr double kPi = 3.14159265358979323846;
const std::string kConfigFile = std::string(VF_SOURCE_DIR) + "/config/sensor.yaml";

// The SPEC 7 instrument with the noise switched off, built in code.
SensorConfig quiet_config() {
  SensorConfig c;
  c.sample_rate_hz = 20000.0;
  c.range_n = 25.0;
  c.adc_bits = 10;
  c.threshold_n = 0.3;
  c.oscillation_rms_n = 0.0;
  c.oscillation_frequency_hz = 4000.0;
  c.oscillation_damping_ratio = 0.3;
  c.noise_rms_n = 0.0;
  c.measurement_duration_s = 30.0;
  c.repetitions = 6;
  c.contact_region = "contact_body";
  c.seed = 1;
  return c;
}

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("vf_sensor_" + std::to_string(::getpid()) + "_" + name)).string();
}

// Adds a half-sine pulse F sin(pi (t - t0) / T) on [t0, t0 + T] to the samples, each sample k
// (at t = k h) taking the mean of the pulse over its interval ((k - 1) h, k h].
void add_half_sine(std::vector<double>& f, double fs, double peak, double t0, double T) {
  const double h = 1.0 / fs;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const double a = std::clamp(k * h - h - t0, 0.0, T), b = std::clamp(k * h - t0, 0.0, T);
    f[k] += peak * T / kPi * (std::cos(kPi * a / T) - std::cos(kPi * b / T)) / h;
  }
}

// Independent reference for the contact body: y'' + 2 zeta w y' + w^2 y = w^2 u integrated by
// classical RK4 with 400 steps per sample, u held over each sample interval.
std::vector<double> rk4_reference(const std::vector<double>& u, const SensorConfig& c) {
  const double w = 2 * kPi * c.oscillation_frequency_hz, z = c.oscillation_damping_ratio;
  const int m = 400;
  const double dt = 1.0 / c.sample_rate_hz / m;
  double y = 0, v = 0;
  std::vector<double> out;
  for (double uk : u) {
    auto acc = [&](double yy, double vv) { return w * w * (uk - yy) - 2 * z * w * vv; };
    for (int i = 0; i < m; ++i) {
      const double k1y = v, k1v = acc(y, v);
      const double k2y = v + 0.5 * dt * k1v, k2v = acc(y + 0.5 * dt * k1y, v + 0.5 * dt * k1v);
      const double k3y = v + 0.5 * dt * k2v, k3v = acc(y + 0.5 * dt * k2y, v + 0.5 * dt * k2v);
      const double k4y = v + dt * k3v, k4v = acc(y + dt * k3y, v + dt * k3v);
      y += dt / 6 * (k1y + 2 * k2y + 2 * k3y + k4y);
      v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
    out.push_back(y);
  }
  return out;
}

std::vector<std::uint16_t> convert(const SensorConfig& c, const std::vector<double>& f) {
  FrontEnd fe(c);
  std::vector<std::uint16_t> counts;
  fe.convert(f.data(), f.size(), counts);
  return counts;
}

std::vector<std::uint16_t> convert(const SensorConfig& c, const NoiseTape& tape, const std::vector<double>& f) {
  FrontEnd fe(c, tape);
  std::vector<std::uint16_t> counts;
  fe.convert(f.data(), f.size(), counts);
  return counts;
}

std::vector<SensorEvent> detect(const SensorConfig& c, const std::vector<std::uint16_t>& counts, double t0 = 0.0) {
  EventDetector d(c);
  std::vector<SensorEvent> ev;
  d.process(t0, counts.data(), counts.size(), ev);
  d.finish(ev);
  return ev;
}

double max_force(const std::vector<std::uint16_t>& counts, double npc) {
  return *std::max_element(counts.begin(), counts.end()) * npc;
}

}  // namespace

// ---- Front end: contact body dynamics and ADC ----

TEST(FrontEnd, ConstantLoadFollowsTheExactStepResponseAndReadsItsValue) {
  const SensorConfig c = quiet_config();
  const double F = 10.0, h = 1.0 / c.sample_rate_hz, npc = newton_per_count(c);
  const auto counts = convert(c, std::vector<double>(400, F));
  // The discretisation is exact: sample k (load held since the start of its interval) lies on the
  // continuous step response at t = (k + 1) h, up to the rounding to counts.
  const double w = 2 * kPi * c.oscillation_frequency_hz, z = c.oscillation_damping_ratio;
  const double sigma = z * w, wd = w * std::sqrt(1 - z * z);
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const double t = (k + 1) * h;
    const double y = F * (1 - std::exp(-sigma * t) * (std::cos(wd * t) + sigma / wd * std::sin(wd * t)));
    ASSERT_LE(std::abs(counts[k] * npc - y), 0.5 * npc + 1e-9) << "sample " << k;
  }
  // It rings: the overshoot is at most the continuous one, exp(-pi zeta / sqrt(1 - zeta^2)) = 37 %,
  // and the samples near its peak (t = pi / wd = 131 us) show most of it.
  const double overshoot = std::exp(-kPi * z / std::sqrt(1 - z * z));
  EXPECT_LE(max_force(counts, npc), F * (1 + overshoot) + 0.5 * npc);
  EXPECT_GE(max_force(counts, npc), F * 1.30);
  // Static gain 1: after the ringing has died (e^-sigma t < 1e-30 after 10 ms) a constant 10 N
  // reads round(10 / newton_per_count) counts exactly.
  const auto expected = static_cast<std::uint16_t>(std::lround(F / npc));
  EXPECT_EQ(expected, 409);
  for (std::size_t k = 200; k < counts.size(); ++k) ASSERT_EQ(counts[k], expected) << "sample " << k;
}

TEST(FrontEnd, HalfSinePulseGivesTheOscillatorResponseAndOneEvent) {
  const SensorConfig c = quiet_config();
  const double fs = c.sample_rate_hz, npc = newton_per_count(c);
  const double F = 5.0, T = 1e-3, t0 = 2e-3;
  std::vector<double> f(400, 0.0);
  add_half_sine(f, fs, F, t0, T);
  const auto counts = convert(c, f);
  const auto ref = rk4_reference(f, c);
  // Sample by sample as the reference, which the ADC clips at 0 where the ringing after the pulse
  // swings into tension.
  for (std::size_t k = 0; k < counts.size(); ++k)
    ASSERT_LE(std::abs(counts[k] * npc - std::max(ref[k], 0.0)), 0.5 * npc + 1e-6) << "sample " << k;
  EXPECT_LT(*std::min_element(ref.begin(), ref.end()), -0.1);  // it does ring
  // The pulse lasts 4 natural periods, so the contact body follows it almost quasi-statically:
  // the reading peaks a few % above F (it would be 2 F for a sudden load).
  const double peak = max_force(counts, npc);
  EXPECT_GE(peak, F);
  EXPECT_LE(peak, 1.05 * F);

  const auto ev = detect(c, counts);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_DOUBLE_EQ(ev[0].peak_force, peak);
  // Above 0.3 N for T (1 - 2 asin(0.3 / F) / pi) = 0.962 ms; samples count in whole periods (one
  // at each end) and the ringing after the pulse stays below the threshold.
  const double above = T * (1 - 2 * std::asin(c.threshold_n / F) / kPi);
  EXPECT_NEAR(ev[0].duration, above, 2.0 / fs);
  // Starts where the load crosses 0.3 N, delayed by the held input (h / 2) and the oscillator's
  // group delay 2 zeta / w = 24 us, rounded to a sample.
  const double crossing = t0 + T * std::asin(c.threshold_n / F) / kPi;
  const double delay = 0.5 / fs + 2 * c.oscillation_damping_ratio / (2 * kPi * c.oscillation_frequency_hz);
  EXPECT_NEAR(ev[0].start_time, crossing + delay, 1.0 / fs);
  // Static gain 1 keeps the area: impulse 2 F T / pi, less the tails below the threshold (0.2 %),
  // +- half a count per sample (0.4 %) and the first ringing lobe (< 1 %).
  EXPECT_NEAR(ev[0].impulse, 2 * F * T / kPi, 0.015 * 2 * F * T / kPi);
}

TEST(FrontEnd, OverlappingContactsAreOneContactWithTheSummedForce) {
  const SensorConfig c = quiet_config();
  const double fs = c.sample_rate_hz, npc = newton_per_count(c), T = 1e-3;
  // Two media on the contact body at once: the load cell reads their sum (SPEC 7).
  std::vector<double> f(400, 0.0);
  add_half_sine(f, fs, 3.0, 2.0e-3, T);
  add_half_sine(f, fs, 4.0, 2.5e-3, T);
  const auto ev = detect(c, convert(c, f));
  ASSERT_EQ(ev.size(), 1u);
  // 3 sin(pi u) + 4 sin(pi (u - 1/2)) peaks at 5 N, more than either pulse alone (4 N reads 4.05 N).
  EXPECT_GE(ev[0].peak_force, 0.98 * 5.0);
  EXPECT_LE(ev[0].peak_force, 1.05 * 5.0);
  EXPECT_NEAR(ev[0].impulse, 2 * 7.0 * T / kPi, 0.015 * 2 * 7.0 * T / kPi);
  // From the first pulse crossing 0.3 N to the second one leaving it.
  const double above = (2.5e-3 + T - T * std::asin(0.3 / 4.0) / kPi) - (2.0e-3 + T * std::asin(0.3 / 3.0) / kPi);
  EXPECT_NEAR(ev[0].duration, above, 2.0 / fs);
  // The same pulses apart are two contacts.
  std::vector<double> g(600, 0.0);
  add_half_sine(g, fs, 3.0, 2.0e-3, T);
  add_half_sine(g, fs, 4.0, 12.0e-3, T);
  const auto apart = detect(c, convert(c, g));
  ASSERT_EQ(apart.size(), 2u);
  EXPECT_NEAR(apart[1].peak_force, 4.0, 0.05 * 4.0 + npc);
}

TEST(FrontEnd, LoadBelowThresholdGivesNoContact) {
  const SensorConfig c = quiet_config();
  std::vector<double> f(2000, 0.0);
  add_half_sine(f, c.sample_rate_hz, 0.28, 5e-3, 5e-3);  // slow: no overshoot to speak of
  const auto counts = convert(c, f);
  EXPECT_LT(max_force(counts, newton_per_count(c)), c.threshold_n);
  EXPECT_TRUE(detect(c, counts).empty());
  // A sudden 0.2 N overshoots to 0.27 N: still below.
  EXPECT_TRUE(detect(c, convert(c, std::vector<double>(2000, 0.2))).empty());
}

TEST(FrontEnd, DefaultNoiseRarelyCrossesTheThreshold) {
  const SensorConfig c = load_sensor_config(kConfigFile);
  ASSERT_GT(c.oscillation_rms_n, 0.0);
  ASSERT_GT(c.noise_rms_n, 0.0);
  const auto n = static_cast<std::size_t>(c.measurement_duration_s * c.sample_rate_hz);
  const double npc = newton_per_count(c);
  // Uncovered, no load: 30 s of noise give (almost) no contacts.
  EXPECT_LE(detect(c, convert(c, std::vector<double>(n, 0.0))).size(), 1u);
  // Covered by media resting on it (0.1 N): reads below 0.3 N almost all the time, on average 0.1 N.
  SensorConfig c2 = c;
  c2.seed = c.seed + 1;
  const auto covered = convert(c2, std::vector<double>(n, 0.1));
  long above = 0;
  double sum = 0;
  for (auto k : covered) {
    above += k * npc >= c.threshold_n;
    sum += k * npc;
  }
  EXPECT_LT(above, static_cast<long>(n / 1000));
  EXPECT_NEAR(sum / n, 0.1, 0.01);
  // Under a load well inside the range the reading scatters with the combined rms
  // sqrt(osc^2 + noise^2 + npc^2 / 12) (uniform rounding error) around the load.
  const std::size_t m = 200000;
  const auto loaded = convert(c2, std::vector<double>(m, 5.0));
  double s1 = 0, s2 = 0;
  for (std::size_t k = 2000; k < m; ++k) {
    s1 += loaded[k] * npc;
    s2 += loaded[k] * npc * loaded[k] * npc;
  }
  const double cnt = m - 2000, mean = s1 / cnt, rms = std::sqrt(s2 / cnt - mean * mean);
  const double expected = std::sqrt(c.oscillation_rms_n * c.oscillation_rms_n + c.noise_rms_n * c.noise_rms_n + npc * npc / 12);
  EXPECT_NEAR(mean, 5.0, 0.005);
  EXPECT_NEAR(rms, expected, 0.015 * expected) << "statistical error about 0.3 %";
}

TEST(FrontEnd, OscillationRingsAtTheNaturalFrequency) {
  SensorConfig c = quiet_config();
  c.oscillation_rms_n = 0.05;
  const std::size_t n = 1 << 16;
  FrontEnd fe(c);
  std::vector<std::uint16_t> counts;
  fe.convert(std::vector<double>(n, 5.0).data(), n, counts);  // 5 N keeps the reading off the zero clip
  // Power at f_n against power at f_n / 3 and 2 f_n (single DFT bins, averaged over blocks). For
  // damping 0.3 the resonance is broad: |H|^2 = 1 / ((1 - r^2)^2 + (2 zeta r)^2) is 2.8 at r = 1,
  // 1.2 at r = 1/3 and 0.1 at r = 2 (continuous; the sampled filter differs near Nyquist).
  auto power = [&](double f) {
    double p = 0;
    const std::size_t block = 1024;
    for (std::size_t b = 0; b + block <= n; b += block) {
      double re = 0, im = 0;
      for (std::size_t k = 0; k < block; ++k) {
        const double x = counts[b + k] - 5.0 / fe.newton_per_count();
        re += x * std::cos(2 * kPi * f * k / c.sample_rate_hz);
        im += x * std::sin(2 * kPi * f * k / c.sample_rate_hz);
      }
      p += re * re + im * im;
    }
    return p;
  };
  const double fn = c.oscillation_frequency_hz;
  EXPECT_GT(power(fn), 1.4 * power(fn / 3));
  EXPECT_GT(power(fn), 5 * power(2 * fn));
}

TEST(FrontEnd, ANoiseTapeGivesTheSameCountsAsDrawingTheNoise) {
  SensorConfig c = load_sensor_config(kConfigFile);
  std::vector<double> load(5000, 0.0);
  for (std::size_t k = 1000; k < 1004; ++k) load[k] = 3.0;
  const auto drawn = convert(c, load);
  const NoiseTape tape = draw_noise(c, load.size());
  FrontEnd taped(c, tape);
  std::vector<std::uint16_t> counts;
  taped.convert(load.data(), 2000, counts);  // in two pieces, as a stream
  // A load refused midway (a force not finite) changes nothing: not the counts so far, not the
  // oscillator, not the place on the tape.
  std::vector<double> bad(load.begin() + 2000, load.begin() + 2600);
  bad[550] = std::nan("");
  EXPECT_THROW(taped.convert(bad.data(), bad.size(), counts), std::invalid_argument);
  EXPECT_EQ(counts.size(), 2000u);
  taped.convert(load.data() + 2000, load.size() - 2000, counts);
  EXPECT_EQ(counts, drawn);
  EXPECT_THROW(taped.convert(load.data(), 1, counts), std::out_of_range);
  // Another damping (a fit of the ringing) with the same tape: the same noise, other dynamics.
  c.oscillation_damping_ratio = 0.6;
  const auto other = convert(c, tape, load);
  EXPECT_EQ(other, convert(c, load));
  EXPECT_NE(other, drawn);
}

// A diagnosis's load: impacts of 0.5 to 20 N, 0.1 to 0.5 ms long, at random times, nil between;
// one impact across sample 30,000 and a medium pressed on for 0.1 s (2,000 samples) at 40,000.
std::vector<double> sparse_impacts(std::size_t samples, double rate, std::uint64_t seed) {
  std::vector<double> load(samples, 0.0);
  vf::dem::Random r(seed);
  for (double t = 100 / rate; t + 0.001 < samples / rate; t += (50 + r.uniform() * 1500) / rate)
    add_half_sine(load, rate, 0.5 + 19.5 * r.uniform(), t, 1e-4 + 4e-4 * r.uniform());
  add_half_sine(load, rate, 5.0, 29995 / rate, 10 / rate);
  add_half_sine(load, rate, 1.5, 40000 / rate, 2000 / rate);
  return load;
}

TEST(FrontEnd, TheUnloadedReadingPlusTheLoadsResponseGivesTheCountsOfTheWholeLoad) {
  SensorConfig c = load_sensor_config(kConfigFile);
  const std::vector<double> load = sparse_impacts(60000, c.sample_rate_hz, 7);
  ASSERT_EQ(load[50], 0.0);
  ASSERT_GT(load[29999] * load[30000], 0.0);
  const auto whole = convert(c, load);  // sample by sample (the same counts as from a tape)
  NoiseTape tape = draw_noise(c, load.size());
  read_unloaded(c, load.size(), tape);
  ASSERT_EQ(tape.unloaded_reading.size(), load.size());
  ASSERT_EQ(tape.unloaded_counts, convert(c, std::vector<double>(load.size(), 0.0)));
  {
    FrontEnd superposed(c, tape);
    std::vector<std::uint16_t> counts;
    superposed.convert(load.data(), 30000, counts);  // in pieces, split within an impact
    std::vector<double> bad(load.begin() + 30000, load.begin() + 31000);
    bad[700] = std::numeric_limits<double>::infinity();
    EXPECT_THROW(superposed.convert(bad.data(), bad.size(), counts), std::invalid_argument);
    EXPECT_EQ(counts.size(), 30000u);
    superposed.convert(load.data() + 30000, 17, counts);
    superposed.convert(load.data() + 30017, load.size() - 30017, counts);
    EXPECT_EQ(counts, whole);
    EXPECT_THROW(superposed.convert(load.data(), 1, counts), std::out_of_range);
  }
  // Between contacts the counts are the unloaded reading's: marked, the mark comes through.
  NoiseTape marked = tape;
  marked.unloaded_counts[50] = 999;
  EXPECT_EQ(convert(c, marked, load)[50], 999);
  EXPECT_NE(whole[50], 999);
  // A load never at rest at zero (an offset of the reading): held at the offset between impacts.
  std::vector<double> offset = load;
  for (double& f : offset) f += 0.2;
  const auto offset_counts = convert(c, tape, offset);
  EXPECT_EQ(offset_counts, convert(c, offset));
  EXPECT_NE(offset_counts, whole);
  // Another damping (a fit of the ringing): the reading was made for 0.3, so sample by sample.
  c.oscillation_damping_ratio = 0.6;
  const auto other = convert(c, tape, load);
  EXPECT_EQ(other, convert(c, load));
  EXPECT_NE(other, whole);
}

TEST(FrontEnd, AdcClipsAtFullScaleAndAtZero) {
  const SensorConfig c = quiet_config();
  FrontEnd fe(c);
  const double npc = fe.newton_per_count();
  EXPECT_DOUBLE_EQ(npc, 25.0 / 1023.0);
  EXPECT_EQ(fe.full_scale_count(), 1023);
  EXPECT_EQ(fe.quantise(25.0), 1023);
  EXPECT_EQ(fe.quantise(1e9), 1023);
  EXPECT_EQ(fe.quantise(-0.01), 0);
  EXPECT_EQ(fe.quantise(0.49 * npc), 0);
  EXPECT_EQ(fe.quantise(0.51 * npc), 1);
  // Overload: 30 N (and its ringing to 40 N) reads full scale, never more.
  const auto over = convert(c, std::vector<double>(400, 30.0));
  EXPECT_EQ(*std::max_element(over.begin(), over.end()), 1023);
  for (std::size_t k = 200; k < over.size(); ++k) ASSERT_EQ(over[k], 1023);
  const auto ev = detect(c, over);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_DOUBLE_EQ(ev[0].peak_force, 1023 * npc);
  // Tension reads 0 counts, also while it rings.
  const auto tension = convert(c, std::vector<double>(400, -5.0));
  for (std::size_t k = 0; k < tension.size(); ++k) ASSERT_EQ(tension[k], 0);
  // Non-finite input is refused.
  std::vector<std::uint16_t> out;
  const double bad[2] = {1.0, std::nan("")};
  EXPECT_THROW(fe.convert(bad, 2, out), std::invalid_argument);
}

TEST(FrontEnd, TheAdcOverABlockCountsAsOneSampleAtATime) {
  const FrontEnd fe(quiet_config());
  const double npc = fe.newton_per_count();
  // Both sides of every rounding edge, of zero and of full scale, and an odd length for the tail.
  std::vector<double> force = {-1e9, -5.0, -2.3 * npc, -0.5 * npc, -1e-300, 0.0, 1e-300, 25.0, 25.0 + npc, 1e9};
  for (int count = 0; count <= 1023; count += 31)
    for (double d : {-1e-12, 0.0, 1e-12}) force.push_back((count + 0.5 + d) * npc);
  if (force.size() % 2 == 0) force.push_back(0.5 * npc);
  std::vector<std::uint16_t> block(force.size());
  fe.quantise(force.data(), force.size(), block.data());
  for (std::size_t k = 0; k < force.size(); ++k) ASSERT_EQ(block[k], fe.quantise(force[k])) << "force " << force[k];
}

// ---- Streaming ----

TEST(Streaming, PiecesGiveTheSameCountsAndContactsAsOneCall) {
  const SensorConfig c = load_sensor_config(kConfigFile);
  const double fs = c.sample_rate_hz, t0 = 12.5;
  std::mt19937_64 rnd(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> f(40000, 0.05);
  for (int i = 0; i < 150; ++i)
    add_half_sine(f, fs, 0.4 + 8 * U(rnd), 2 * U(rnd), 1e-4 + 2e-3 * U(rnd));

  FrontEnd fe_one(c), fe_pieces(c);
  EventDetector det_one(c), det_pieces(c);
  std::vector<std::uint16_t> counts_one, counts_pieces;
  std::vector<SensorEvent> ev_one, ev_pieces;
  fe_one.convert(f.data(), f.size(), counts_one);
  det_one.process(t0, counts_one.data(), counts_one.size(), ev_one);
  det_one.finish(ev_one);

  std::vector<std::size_t> cuts;
  std::size_t at = 0;
  while (at < f.size()) {
    const std::size_t len = std::min<std::size_t>(f.size() - at, rnd() % 200);  // also empty pieces
    std::vector<std::uint16_t> piece;
    fe_pieces.convert(f.data() + at, len, piece);
    det_pieces.process(t0 + at / fs, piece.data(), piece.size(), ev_pieces);
    counts_pieces.insert(counts_pieces.end(), piece.begin(), piece.end());
    at += len;
    cuts.push_back(at);
  }
  det_pieces.finish(ev_pieces);

  EXPECT_EQ(counts_pieces, counts_one);
  ASSERT_GT(ev_one.size(), 50u);
  ASSERT_EQ(ev_pieces.size(), ev_one.size());
  int spanning = 0;
  for (std::size_t i = 0; i < ev_one.size(); ++i) {
    EXPECT_EQ(ev_pieces[i].start_time, ev_one[i].start_time);
    EXPECT_EQ(ev_pieces[i].duration, ev_one[i].duration);
    EXPECT_EQ(ev_pieces[i].peak_force, ev_one[i].peak_force);
    EXPECT_EQ(ev_pieces[i].impulse, ev_one[i].impulse);
    const double first = (ev_one[i].start_time - t0) * fs, last = first + ev_one[i].duration * fs;
    for (std::size_t cut : cuts) spanning += cut > first + 0.5 && cut < last - 0.5;
  }
  EXPECT_GT(spanning, 10) << "too few contacts span a piece boundary to test the joining";
}

TEST(Streaming, AGapClosesTheOpenContact) {
  const SensorConfig c = quiet_config();
  EventDetector d(c);
  std::vector<SensorEvent> ev;
  const std::vector<std::uint16_t> on(10, 100), off(10, 0);
  d.process(1.0, on.data(), on.size(), ev);
  EXPECT_TRUE(ev.empty());
  EXPECT_TRUE(d.in_contact());
  EXPECT_DOUBLE_EQ(d.settled_until(), 1.0);
  d.process(2.0, on.data(), on.size(), ev);  // not 1.0 + 10 / fs: a gap
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_DOUBLE_EQ(ev[0].start_time, 1.0);
  EXPECT_DOUBLE_EQ(ev[0].duration, 10 / c.sample_rate_hz);
  EXPECT_DOUBLE_EQ(ev[0].impulse, 10 * 100 * newton_per_count(c) / c.sample_rate_hz);
  d.process(2.0 + 10 / c.sample_rate_hz, off.data(), off.size(), ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_DOUBLE_EQ(ev[1].start_time, 2.0);
  EXPECT_DOUBLE_EQ(d.settled_until(), 2.0 + 20 / c.sample_rate_hz);
}

TEST(EventDetector, ThresholdIsAppliedToTheCountsInNewton) {
  const SensorConfig c = quiet_config();
  const double npc = newton_per_count(c);
  // 12 counts = 0.293 N is below 0.3 N, 13 counts = 0.318 N is at or above it.
  ASSERT_LT(12 * npc, c.threshold_n);
  ASSERT_GE(13 * npc, c.threshold_n);
  const std::vector<std::uint16_t> s = {0, 12, 13, 13, 40, 12, 13, 0};
  const auto ev = detect(c, s, 0.0);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_DOUBLE_EQ(ev[0].start_time, 2 / c.sample_rate_hz);
  EXPECT_DOUBLE_EQ(ev[0].duration, 3 / c.sample_rate_hz);
  EXPECT_DOUBLE_EQ(ev[0].peak_force, 40 * npc);
  EXPECT_DOUBLE_EQ(ev[0].impulse, (13 + 13 + 40) * npc / c.sample_rate_hz);
  EXPECT_DOUBLE_EQ(ev[1].start_time, 6 / c.sample_rate_hz);
  // "At or above": a threshold of exactly 13 counts takes the 13-count samples.
  SensorConfig at = c;
  at.threshold_n = 13 * npc;
  const auto ev_at = detect(at, s, 0.0);
  ASSERT_EQ(ev_at.size(), 2u);
  EXPECT_DOUBLE_EQ(ev_at[0].duration, 3 / c.sample_rate_hz);
  // A contact still open at the end is closed by finish().
  EventDetector d(c);
  std::vector<SensorEvent> out;
  const std::vector<std::uint16_t> open = {0, 20, 20};
  d.process(0.0, open.data(), open.size(), out);
  EXPECT_TRUE(out.empty());
  d.finish(out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].duration, 2 / c.sample_rate_hz);
}

TEST(EventDetector, ALongStreamGivesTheRunsOfTheSamplesAtOrAboveTheThreshold) {
  SensorConfig c = quiet_config();
  const double npc = newton_per_count(c);
  // Contacts of every length at every place among 8 samples (the detector skips counts below the
  // threshold eight at a time), with the counts next to the threshold, and one at the very end.
  std::vector<std::uint16_t> s(2000, 0);
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    const double u = uniform(gen);
    s[k] = u < 0.6 ? 0 : u < 0.75 ? 12 : u < 0.85 ? 13 : static_cast<std::uint16_t>(14 + 1000 * uniform(gen));
  }
  s.back() = 40;
  for (double threshold : {c.threshold_n, 13 * npc, 12.5 * npc, 1023 * npc}) {
    c.threshold_n = threshold;
    std::vector<SensorEvent> expected;  // by the definition: runs of counts * npc >= threshold
    for (std::size_t k = 0; k < s.size();) {
      if (s[k] * npc < threshold) { ++k; continue; }
      std::size_t end = k;
      double peak = 0, sum = 0;
      for (; end < s.size() && s[end] * npc >= threshold; ++end) peak = std::max(peak, s[end] * npc), sum += s[end] * npc;
      expected.push_back({k / c.sample_rate_hz, (end - k) / c.sample_rate_hz, peak, sum / c.sample_rate_hz});
      k = end;
    }
    const auto got = detect(c, s, 0.0);
    ASSERT_EQ(got.size(), expected.size()) << "threshold " << threshold;
    for (std::size_t e = 0; e < got.size(); ++e) {
      EXPECT_DOUBLE_EQ(got[e].start_time, expected[e].start_time) << "event " << e;
      EXPECT_DOUBLE_EQ(got[e].duration, expected[e].duration) << "event " << e;
      EXPECT_EQ(got[e].peak_force, expected[e].peak_force) << "event " << e;
      EXPECT_EQ(got[e].impulse, expected[e].impulse) << "event " << e;
    }
  }
}

// ---- Measurement protocol ----

TEST(MeasurementSeries, WindowsGiveMeanForceFrequencyAndScatter) {
  SensorConfig c = quiet_config();
  c.repetitions = 3;
  const double t0 = 100.0, D = c.measurement_duration_s;
  MeasurementSeries s(c);
  EXPECT_THROW(s.add({t0, 1e-3, 1.0, 1e-3}), std::logic_error);
  s.start(t0);
  auto ev = [](double t, double peak) { return SensorEvent{t, 1e-3, peak, 1e-3 * peak}; };
  s.add(ev(t0 - 1.0, 9.0));  // before the start: not counted
  s.add(ev(t0, 1.0));        // window 1: peaks 1, 2, 3
  s.add(ev(t0 + 10.0, 2.0));
  s.add(ev(t0 + D - 1.0 / c.sample_rate_hz, 3.0));  // the last sample of window 1
  s.add(ev(t0 + D, 4.0));    // the first sample of window 2: peak 4; window 3: none
  std::vector<MeasurementSummary> out;
  s.advance(t0 + D - 1.0 / c.sample_rate_hz, out);  // the last sample of window 1 still to come
  EXPECT_TRUE(out.empty());
  s.advance(t0 + D, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].measurement, 1);
  EXPECT_EQ(out[0].repetitions, 3);
  EXPECT_DOUBLE_EQ(out[0].measurement_duration, D);
  EXPECT_EQ(out[0].contacts, 3);
  EXPECT_DOUBLE_EQ(out[0].mean_force, 2.0);
  EXPECT_DOUBLE_EQ(out[0].contact_frequency, 3 / D);
  EXPECT_DOUBLE_EQ(out[0].mean_force_mean, 2.0);
  EXPECT_DOUBLE_EQ(out[0].mean_force_std, 0.0);
  EXPECT_DOUBLE_EQ(out[0].contact_frequency_std, 0.0);
  EXPECT_FALSE(out[0].complete);
  s.add(ev(t0 + 5.0, 7.0));  // window 1 is summarised already: not counted
  EXPECT_EQ(s.ignored(), 2);
  s.advance(t0 + 3 * D + 5.0, out);  // windows 2 and 3 at once
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].contacts, 1);
  EXPECT_DOUBLE_EQ(out[1].mean_force, 4.0);
  EXPECT_EQ(out[2].measurement, 3);
  EXPECT_EQ(out[2].contacts, 0);
  EXPECT_DOUBLE_EQ(out[2].mean_force, 0.0);
  EXPECT_DOUBLE_EQ(out[2].contact_frequency, 0.0);
  // Means over the windows (2, 4, 0) and (3, 1, 0) / D; sample standard deviations.
  EXPECT_DOUBLE_EQ(out[2].mean_force_mean, 2.0);
  EXPECT_DOUBLE_EQ(out[2].mean_force_std, 2.0);
  EXPECT_DOUBLE_EQ(out[2].contact_frequency_mean, 4.0 / 3.0 / D);
  EXPECT_NEAR(out[2].contact_frequency_std, std::sqrt(((3 - 4.0 / 3) * (3 - 4.0 / 3) + (1 - 4.0 / 3) * (1 - 4.0 / 3) +
                                                       (4.0 / 3) * (4.0 / 3)) / 2) / D, 1e-15);
  EXPECT_DOUBLE_EQ(out[1].mean_force_std, std::sqrt(2.0));
  EXPECT_FALSE(out[1].complete);
  EXPECT_TRUE(out[2].complete);
  EXPECT_TRUE(s.complete());
  // Nothing after the last repetition.
  s.add(ev(t0 + 3 * D + 1.0, 5.0));
  s.advance(t0 + 10 * D, out);
  EXPECT_EQ(out.size(), 3u);
}

TEST(MeasurementSeries, AContactOverTheWindowEndCountsInItsWindow) {
  SensorConfig c = quiet_config();
  c.measurement_duration_s = 0.01;  // 200 samples
  c.repetitions = 2;
  EventDetector d(c);
  MeasurementSeries s(c, 0.0);
  std::vector<std::uint16_t> counts(400, 0);
  for (int k = 190; k < 215; ++k) counts[k] = 100;  // a contact from sample 190 to 214
  std::vector<SensorEvent> ev;
  std::vector<MeasurementSummary> out;
  for (std::size_t at = 0; at < counts.size(); at += 50) {
    d.process(at / c.sample_rate_hz, counts.data() + at, 50, ev);
    for (const auto& e : ev) s.add(e);
    ev.clear();
    s.advance(d.settled_until(), out);
    if (at == 150) EXPECT_TRUE(out.empty()) << "window 1 closed while its contact was open";
  }
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].contacts, 1);
  EXPECT_EQ(out[1].contacts, 0);
}

// ---- SD-card log ----

TEST(SdLog, RoundTripIsExact) {
  const std::string f = temp_file("roundtrip.log");
  const SdLogHeader h{20000.0, 25.0, 10, 1234.56789012345, "VF emulated sensor #1", "run: 300 rpm, RS 11 G; x = 0.1"};
  std::vector<std::uint16_t> counts(12345);
  std::mt19937_64 rnd(3);
  for (auto& k : counts) k = static_cast<std::uint16_t>(rnd() % 1024);
  counts[0] = 1023;
  counts[1] = 0;
  {
    SdLogWriter w(f, h);
    w.append(counts.data(), 1000);
    w.append(counts.data() + 1000, 0);
    w.append(counts.data() + 1000, counts.size() - 1000);
    EXPECT_EQ(w.samples(), counts.size());
    w.close();
    w.close();  // twice is harmless
  }
  const SdLog log = read_sd_log(f);
  EXPECT_EQ(log.header.sample_rate_hz, h.sample_rate_hz);
  EXPECT_EQ(log.header.range_n, h.range_n);
  EXPECT_EQ(log.header.adc_bits, h.adc_bits);
  EXPECT_EQ(log.header.start_time, h.start_time);
  EXPECT_EQ(log.header.device, h.device);
  EXPECT_EQ(log.header.note, h.note);
  EXPECT_EQ(log.counts, counts);
  // Plain layout: ASCII header, then 2 bytes per sample, little-endian.
  std::ifstream in(f, std::ios::binary);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "VFSENSORLOG 1");
  // close() wrote the number of samples into the header.
  while (std::getline(in, line) && line.rfind("samples:", 0) != 0) {
  }
  EXPECT_EQ(std::stoul(line.substr(8)), counts.size()) << line;
  const auto size = std::filesystem::file_size(f);
  in.seekg(static_cast<std::streamoff>(size - 2 * counts.size()));
  unsigned char b[2];
  in.read(reinterpret_cast<char*>(b), 2);
  EXPECT_EQ(b[0] | (b[1] << 8), 1023);
  std::filesystem::remove(f);
}

TEST(SdLog, WriterWithoutCloseLeavesAValidFile) {
  const std::string f = temp_file("noclose.log");
  const std::vector<std::uint16_t> counts = {1, 2, 3, 1000};
  {
    SdLogWriter w(f, {20000.0, 25.0, 10, 0.0, "emulated", "virtual_finishing"});
    w.append(counts.data(), counts.size());
  }  // destructor
  EXPECT_EQ(read_sd_log(f).counts, counts);
  // A writer that never closed (power lost): the header says "open", the size gives the count.
  std::string text;
  {
    std::ifstream in(f, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto at = text.find("samples:");
  ASSERT_NE(at, std::string::npos);
  const auto eol = text.find('\n', at);
  text.replace(at, eol - at, "samples: open");
  {
    std::ofstream out(f, std::ios::binary | std::ios::trunc);
    out << text;
  }
  EXPECT_EQ(read_sd_log(f).counts, counts);
  // A count above full scale is never written.
  SdLogWriter w(f, {20000.0, 25.0, 10, 0.0, "emulated", "x"});
  const std::uint16_t big = 1024;
  EXPECT_THROW(w.append(&big, 1), ConfigError);
  EXPECT_THROW(SdLogWriter(f, {20000.0, 25.0, 10, 0.0, "two\nlines", "x"}), ConfigError);
  w.close();
  std::filesystem::remove(f);
}

TEST(SdLog, BrokenFilesAreRefusedNamingTheFile) {
  const std::string good = temp_file("good.log");
  const std::vector<std::uint16_t> counts = {5, 600, 1023, 0, 17};
  {
    SdLogWriter w(good, {20000.0, 25.0, 10, 3.0, "emulated", "virtual_finishing"});
    w.append(counts.data(), counts.size());
  }
  std::string text;
  {
    std::ifstream in(good, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto refused = [&](const std::string& name, const std::string& content, const std::string& what) {
    const std::string f = temp_file(name);
    {
      std::ofstream out(f, std::ios::binary | std::ios::trunc);
      out << content;
    }
    try {
      read_sd_log(f);
      ADD_FAILURE() << name << " was accepted";
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(f), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
    std::filesystem::remove(f);
  };
  refused("magic.log", "VFSENSORLUG 1" + text.substr(13), "bad magic");
  refused("version.log", "VFSENSORLOG 2" + text.substr(13), "version");
  refused("truncated.log", text.substr(0, text.size() - 3), "truncated");
  refused("trailing.log", text + "xx", "bytes after");
  refused("header_cut.log", text.substr(0, 40), "truncated header");
  refused("empty.log", "", "empty");
  std::string over = text;
  over[over.size() - 4] = static_cast<char>(0x00);  // sample 3 = 0x0400 = 1024
  over[over.size() - 3] = static_cast<char>(0x04);
  refused("over.log", over, "sample 3 = 1024");
  std::string no_rate = text;
  no_rate.replace(no_rate.find("sample_rate_hz"), 14, "sample_rate_xx");
  refused("missing.log", no_rate, "sample_rate_hz");
  std::string bad_bits = text;
  bad_bits.replace(bad_bits.find("adc_bits: 10"), 12, "adc_bits: 17");
  refused("bits.log", bad_bits, "adc_bits");
  EXPECT_THROW(read_sd_log(temp_file("does_not_exist.log")), ConfigError);
  std::filesystem::remove(good);
}

// ---- Config ----

TEST(SensorConfig, DefaultFileLoadsWithTheSpecValues) {
  const SensorConfig c = load_sensor_config(kConfigFile);
  EXPECT_EQ(c.sample_rate_hz, 20000.0);
  EXPECT_EQ(c.range_n, 25.0);
  EXPECT_EQ(c.adc_bits, 10);
  EXPECT_EQ(c.threshold_n, 0.3);
  EXPECT_EQ(c.measurement_duration_s, 30.0);
  EXPECT_EQ(c.repetitions, 6);
  EXPECT_EQ(c.contact_region, "contact_body");
  // The noise sits about 5 sigma below the threshold (config comment).
  const double sigma = std::hypot(c.oscillation_rms_n, c.noise_rms_n);
  EXPECT_GT(c.threshold_n / sigma, 5.0);
  EXPECT_LT(c.threshold_n / sigma, 6.0);
  EXPECT_LT(c.oscillation_frequency_hz, c.sample_rate_hz / 2);
}

TEST(SensorConfig, BadValuesAreRefusedNamingTheKey) {
  const YAML::Node file = YAML::LoadFile(kConfigFile);
  auto refused = [&](const std::string& key, const std::string& value) {
    YAML::Node copy = YAML::Clone(file);
    if (value == "<missing>")
      copy["sensor"].remove(key);
    else
      copy["sensor"][key] = YAML::Load(value);
    try {
      parse_sensor_config(vf::dem::YamlReader(copy["sensor"], "bad_sensor.yaml", "sensor"));
      ADD_FAILURE() << key << ": " << value << " was accepted";
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("bad_sensor.yaml"), std::string::npos) << m;
      EXPECT_NE(m.find("sensor." + key), std::string::npos) << m;
    }
  };
  refused("adc_bits", "0");
  refused("adc_bits", "17");
  refused("adc_bits", "10.5");
  refused("threshold_n", "-0.3");
  refused("threshold_n", "30");  // above the range
  refused("sample_rate_hz", "0");
  refused("oscillation_frequency_hz", "12000");  // above Nyquist
  refused("oscillation_damping_ratio", "1.0");
  refused("oscillation_rms_n", "-0.01");
  refused("noise_rms_n", "abc");
  refused("measurement_duration_s", "0");
  refused("repetitions", "0");
  refused("contact_region", "''");
  refused("seed", "-1");
  refused("range_n", "<missing>");
  refused("threshhold_n", "0.3");  // a typo is an unknown key
  // A config built in code is checked the same way.
  SensorConfig c = quiet_config();
  c.adc_bits = 0;
  try {
    FrontEnd fe(c);
    ADD_FAILURE() << "adc_bits 0 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("adc_bits"), std::string::npos) << e.what();
  }
  c = quiet_config();
  c.threshold_n = -1;
  EXPECT_THROW(EventDetector d(c), ConfigError);
  EXPECT_THROW(load_sensor_config(temp_file("missing.yaml")), ConfigError);
}
