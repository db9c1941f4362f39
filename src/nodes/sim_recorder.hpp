// What the simulator puts out, as a FrameSink: /clock, media state, tf, the scene layout, and
// per time slice the ended contacts on the pieces and the load on the sensor's contact body.
// The same class drives the live node (Out publishes) and the offline runner (Out writes a bag),
// so both give the same messages. Out needs put(topic, message, stamp, latched).
#pragma once

#include <rosgraph_msgs/Clock.h>

#include "conversions.hpp"
#include "virtual_finishing/experiments/experiment.hpp"

namespace vf::nodes {

struct RecorderPeriods {
  double clock = 0.001;        // s, simulated time between /clock messages (= the frame period)
  double media = 0.02;         // s, between media states and tf
  double contact_slice = 0.01; // s, between contact and load batches
  double load_sample = 5e-5;   // s, between load samples (the sensor's sample period)
  std::string load_region = "contact_body";
  // The experiment config override that makes the experiment call the recorder once per clock period.
  std::string frame_period_override() const { return "output_period=" + std::to_string(clock); }
};

template <class Out>
class SimRecorder : public experiments::FrameSink {
 public:
  SimRecorder(Out& out, const RecorderPeriods& p) : out_(out), p_(p), stream_(p.load_sample, p.load_region) {}

  void on_layout(dem::Simulation& sim, const experiments::RunLayout& layout) override {
    follow(sim);
    layout_ = layout;
    if (!layout.pieces.empty()) {
      if (!observing_) sim.add_observer(&stream_);
      observing_ = true;
      stream_.set_layout(sim, layout);
      if (next_slice_ < 0.0) {
        next_slice_ = now(sim) + p_.contact_slice;
        slice_start_ = now(sim);
      }
    }
    out_.put("/dem/layout", to_msg(layout, experiment_, now(sim)), sim_stamp(now(sim)), true);
  }

  void write(const dem::Simulation& sim) override {
    follow(sim);
    const double t = now(sim);
    rosgraph_msgs::Clock clock;
    clock.clock = sim_stamp(t);
    out_.put("/clock", clock, clock.clock, false);
    const double eps = 0.5 * sim.timestep();
    if (t + eps >= next_media_) {
      out_.put("/dem/media", media_state(sim, layout_, t), sim_stamp(t), false);
      const tf2_msgs::TFMessage tf = frame_transforms(sim, layout_, t);
      if (!tf.transforms.empty()) out_.put("/tf", tf, sim_stamp(t), false);
      next_media_ = t + p_.media - eps;
    }
    if (next_slice_ >= 0.0 && t + eps >= next_slice_) flush(t);
  }

  void on_end(const dem::Simulation& sim) override { finish(sim); }

  // Puts out what is left of the last slice (once).
  void finish(const dem::Simulation& sim) {
    if (finished_) return;
    finished_ = true;
    if (next_slice_ >= 0.0) flush(now(sim));
  }

  void set_experiment(const std::string& name) { experiment_ = name; }
  const RecorderPeriods& periods() const { return p_; }
  double session_time(const dem::Simulation& sim) const { return offset_ + sim.time(); }

  // A stop asked for by the user (Ctrl-C, ~stop; stop_wanted says whether one is). A run that
  // asks stop_requested (a machine run once its fill is made) ends itself after the frame and
  // writes its summary, so write must not throw; before it has asked (a pour, a calibration
  // run) a subclass's write stops it by a throw when must_throw says so. One run per recorder.
  bool stop_requested() const override {
    asked_ = true;
    stopped_ = stopped_ || stop_wanted();
    return stopped_;
  }
  bool must_throw() const { return !asked_ && stop_wanted(); }
  bool stopped() const { return stopped_; }   // the run ended itself on the request

 protected:
  virtual bool stop_wanted() const { return false; }

 private:
  // Calibration experiments run one simulation per trial, each from t = 0; session time goes
  // on across them so that /clock never runs backwards.
  void follow(const dem::Simulation& sim) {
    if (&sim != sim_ || sim.time() < last_time_) {
      if (sim_) offset_ += last_time_ + p_.clock;
      sim_ = &sim;
      observing_ = false;
    }
    last_time_ = sim.time();
  }
  double now(const dem::Simulation& sim) const { return offset_ + sim.time(); }

  void flush(double t) {
    out_.put("/dem/contacts", to_msg(stream_.take_contacts(), layout_, slice_start_, t), sim_stamp(t), false);
    for (const experiments::RegionLoad& l : stream_.take_loads())
      out_.put("/dem/surface_load", to_msg(l, layout_, offset_), sim_stamp(offset_ + l.start_time), false);
    slice_start_ = t;
    next_slice_ = t + p_.contact_slice;
  }

  Out& out_;
  RecorderPeriods p_;
  experiments::ContactStream stream_;
  experiments::RunLayout layout_;
  std::string experiment_;
  const dem::Simulation* sim_ = nullptr;
  bool observing_ = false, finished_ = false;
  double offset_ = 0.0, last_time_ = 0.0;
  double next_media_ = 0.0, next_slice_ = -1.0, slice_start_ = 0.0;
  mutable bool asked_ = false, stopped_ = false;
};

}  // namespace vf::nodes
