#include "virtual_finishing/diagnose/replay.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/dem/random.hpp"
#include "virtual_finishing/sensor/event_detector.hpp"
#include "virtual_finishing/sensor/front_end.hpp"

namespace vf::diagnose {

namespace {

// Duration of a linear spring-dashpot impact (s): pi / damped natural frequency.
double linear_duration(double m, double k, double zeta) {
  return M_PI / (std::sqrt(k / m) * std::sqrt(std::max(1e-6, 1.0 - zeta * zeta)));
}

double restitution_from_damping(double zeta) { return std::exp(-M_PI * zeta / std::sqrt(std::max(1e-12, 1.0 - zeta * zeta))); }

bool lasting(const SensorContact& c, const ReplaySettings& s) {
  return c.duration > s.enduring_factor * linear_duration(c.effective_mass, c.stiffness, c.damping_ratio);
}

// Adds the impulse force * dt of [t, t + dt) to the samples it overlaps, in proportion, so each
// sample holds the mean force over its interval (what the front end expects).
void deposit(std::vector<double>& out, std::size_t first, double phase, double t, double force, double dt,
             double rate) {
  double x0 = phase + t * rate;
  const double x1 = x0 + dt * rate;
  while (x0 < x1) {
    const double cell = std::floor(x0);
    const double end = std::min(x1, cell + 1.0);
    const std::size_t j = first + static_cast<std::size_t>(cell);
    if (j >= out.size()) return;
    out[j] += force * (end - x0);
    x0 = end;
  }
}

}  // namespace

double wear_mass_factor(const ModelParameters& p, double process_time_h) {
  return std::max(0.5, 1.0 - p.wear_rate * process_time_h);
}

int impact_pulse(const SensorContact& c, const ModelParameters& p, const ReplaySettings& s, double mass_factor,
                 double rate, double phase, std::vector<double>& out, std::size_t first) {
  const double m = c.effective_mass * mass_factor;
  // k = f_k E L: the media's side scales with their size, L ~ m^(1/3).
  const double k = c.stiffness * p.stiffness_scale * std::cbrt(mass_factor);
  const double v = c.approach_speed;
  if (!(v > 0.0) || !(m > 0.0) || !(k > 0.0)) return 0;
  double e = restitution_from_damping(c.damping_ratio);
  if (p.lubrication_speed > 0.0) e *= std::max(0.01, 1.0 - p.lubrication_speed / v);
  const double zeta = dem::damping_ratio_from_restitution(e);
  const double n = p.force_exponent;
  double big_k = k;
  if (n != 1.0) {
    // Same undamped peak as the linear law at the reference speed (energy balance at s_max).
    const double vr = s.reference_speed > 0.0 ? s.reference_speed : v;
    big_k = std::pow(vr * std::sqrt(k * m), n + 1.0) / std::pow(0.5 * (n + 1.0) * m * vr * vr, n);
  }
  const double dt = linear_duration(m, k, zeta) / s.steps_per_impact;
  double x = 0.0, xd = v, t = 0.0;
  const double t_max = 50.0 * linear_duration(m, k, zeta);
  const double linear_damping = 2.0 * zeta * std::sqrt(m * k);
  while (t < t_max) {
    const double x_mid = x + 0.5 * dt * xd;   // leapfrog (drift, kick, drift): the spring part keeps its energy
    double spring = big_k * std::max(0.0, x_mid), damping = linear_damping;
    if (n != 1.0) {
      // One power a step, x^(n - 1), for the force and the local stiffness (the same but for
      // round-off): the two calls were a fifth of a diagnosis fitting the Hertz law. The linear
      // law calls none.
      const double power = std::pow(std::max(1e-15, x_mid), n - 1.0);
      spring *= power;
      damping = 2.0 * zeta * std::sqrt(m * n * big_k * power);
    }
    const double force = std::max(0.0, spring + damping * xd);
    deposit(out, first, phase, t, force, dt, rate);
    xd -= force / m * dt;
    x = x_mid + 0.5 * dt * xd;
    t += dt;
    if (x <= 0.0) break;
  }
  return static_cast<int>(phase + t * rate) + 1;
}

std::vector<double> replay_load(const ContactPopulation& population, const ModelParameters& p,
                                const ReplaySettings& s, const ReplayWindow& w, double rate, std::uint64_t seed,
                                std::uint64_t pool_seed) {
  std::vector<double> out(static_cast<std::size_t>(std::llround(w.duration * rate)), 0.0);
  // Two streams, impacts and lasting contacts, both from anywhere on the case at the case's rate
  // times the contact body's share of its area: the sensor tumbles, so over a measurement every
  // face meets the flow and lies on the bed alike. The contact body's own few contacts would leave
  // to chance whether a short run saw it pressed by the bed (0 or 70 lasting contacts a second).
  std::vector<const SensorContact*> impacts, pressed;
  for (const SensorContact& c : population.sensor) (lasting(c, s) ? pressed : impacts).push_back(&c);
  if (population.sensor.empty() || !(population.contact_body_rate > 0.0)) return out;
  const double impact_share = static_cast<double>(impacts.size()) / population.sensor.size();
  if (pool_seed != 0) {
    dem::Random r(pool_seed);
    for (auto* pool : {&impacts, &pressed}) {
      std::vector<const SensorContact*> resampled(pool->size());
      for (auto& c : resampled) c = (*pool)[std::min(pool->size() - 1, static_cast<std::size_t>(r.uniform() * pool->size()))];
      pool->swap(resampled);
    }
  }
  ModelParameters scaled = p;
  scaled.stiffness_scale *= population.stiffness_rescale;
  dem::Random r(seed);
  std::unordered_map<std::size_t, std::vector<double>> half_sines;  // by length in samples
  for (double t = 0.0;;) {
    t += -std::log(std::max(1e-300, r.uniform())) / population.contact_body_rate;
    if (t >= w.duration) break;
    const auto& pool = r.uniform() < impact_share ? impacts : pressed;
    const SensorContact& c = *pool[std::min(pool.size() - 1, static_cast<std::size_t>(r.uniform() * pool.size()))];
    const double mass_factor = wear_mass_factor(p, w.process_time_h + t / 3600.0);
    const double x = t * rate;
    const std::size_t first = static_cast<std::size_t>(x);
    if (!lasting(c, s)) {
      impact_pulse(c, scaled, s, mass_factor, rate, x - first, out, first);
      continue;
    }
    // A lasting contact (the bed pressing a medium onto the body): its load follows the media's
    // weight, not the contact law; replayed as a half sine of the recorded peak and duration.
    const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(c.duration * rate));
    std::vector<double>& shape = half_sines[n];  // the same few contacts recur: their sines once
    if (shape.empty())
      for (std::size_t j = 0; j < n; ++j) shape.push_back(std::sin(M_PI * (j + 0.5) / n));
    for (std::size_t j = 0; j < n && first + j < out.size(); ++j) out[first + j] += c.peak_force * mass_factor * shape[j];
  }
  return out;
}

std::vector<std::uint16_t> instrument_counts(std::vector<double> load, const sensor::SensorConfig& base,
                                             const ModelParameters& p, std::uint64_t seed, const sensor::NoiseTape* tape) {
  sensor::SensorConfig c = base;
  c.oscillation_damping_ratio = p.ringing_damping;
  c.seed = seed;
  sensor::FrontEnd front = tape ? sensor::FrontEnd(c, *tape) : sensor::FrontEnd(c);
  if (p.zero_offset_n != 0.0)
    for (double& f : load) f += p.zero_offset_n;
  std::vector<std::uint16_t> counts;
  front.convert(load.data(), load.size(), counts);
  return counts;
}

std::vector<sensor::SensorEvent> detect_events(const std::vector<std::uint16_t>& counts,
                                               const sensor::SensorConfig& base, double t0) {
  sensor::EventDetector d(base);
  std::vector<sensor::SensorEvent> events;
  d.process(t0, counts.data(), counts.size(), events);
  d.finish(events);
  return events;
}

std::vector<double> dra_profile(const ContactPopulation& population, const ModelParameters& p,
                                const predict::PredictorConfig& predictor, const std::vector<double>& centres,
                                double kernel, double process_time_h, std::uint64_t pool_seed) {
  std::vector<const FaceContact*> pool;
  for (const FaceContact& c : population.face) pool.push_back(&c);
  if (pool_seed != 0 && !pool.empty()) {
    dem::Random r(pool_seed);
    std::vector<const FaceContact*> resampled(pool.size());
    for (auto& c : resampled) c = pool[std::min(pool.size() - 1, static_cast<std::size_t>(r.uniform() * pool.size()))];
    pool.swap(resampled);
  }
  const double width = population.face_width;
  const double mass = wear_mass_factor(p, 0.5 * process_time_h);  // mean over the process
  const double sliding_weight = predictor.sliding_work_weight + p.sliding_weight;
  const double length = population.face_length > 0 ? population.face_length : width;
  // Epanechnikov, of half-width `kernel`: a contact spreads its work no further than that. With a
  // kernel of unbounded support the concave law turned the faint tail of a contact's work into
  // dRa: where no medium can touch the face (next to variant B's adapters, SPEC 8) a Gaussian
  // predicted about half the machining of the face's middle.
  const auto spread = [kernel](double d) {
    const double u = d / kernel;
    return u * u < 1.0 ? 0.75 * (1.0 - u * u) / kernel : 0.0;
  };
  std::vector<double> out;
  for (double x : centres) {
    double density = 0.0;  // J/m across the face
    for (const FaceContact* c : pool)  // mirrored at both edges: no work leaks off the face
      density += (c->work + sliding_weight * c->sliding_work) *
                 (spread(x - c->x_w) + spread(x + c->x_w) + spread(2 * width - x - c->x_w));
    // W/m^2: the work on the run's measured faces (the strip of them whose contacts are kept) over
    // their area and the run's time.
    const double intensity = mass * density / (population.simulated_time * length * population.faces);
    double dra = intensity > 0.0 ? predictor.coefficient * p.coefficient_scale * std::pow(intensity, predictor.exponent) : 0.0;
    dra = std::min(dra, predictor.max_dra_percent);
    out.push_back(100.0 * (1.0 - (1.0 - dra / 100.0) * (1.0 - p.fluid_removal)));
  }
  return out;
}

}  // namespace vf::diagnose
