// Multi-rate heading fusion (paper section 2.2, Fig. 5): the vision angle error arrives at
// camera rate, late; the IMU heading and the encoder distance arrive at a higher rate. Between
// frames the heading error is propagated with the IMU's heading change since the frame was
// captured, minus the road's own turn over the distance travelled:
//   theta(t) = theta_anchor + [psi(t) - psi(t_c)] - kappa * [s(t) - s(t_c)]      (to first order)
// where t_c is the capture stamp of the anchoring frame, psi the (unwrapped) IMU heading, s the
// encoder distance and kappa the road curvature from the same frame's lane fit. psi and s at
// t_c are interpolated in short ring buffers of IMU and encoder samples, so a frame delivered
// 100 ms after it was taken re-anchors the estimate at the right time. A constant IMU bias
// cancels in psi(t) - psi(t_c) except for its growth since t_c.
//
// The distance error is propagated alongside it (a separate estimate, LateralEstimate). Vision
// measures both at a point P, d = lever_arm_m ahead of the point whose path the encoder
// measures (the rear axle): the camera's ground point, or wherever the lane fit is evaluated.
// e and theta are taken against the road at P. The exact kinematics of P, per heading change
// dpsi and distance ds of the car, are integrated (midpoint rule, between IMU samples):
//   dtheta = dpsi - kappa * (cos(theta) ds - d sin(theta) dpsi) / (1 - kappa e)
//   de     = sin(theta) ds + d cos(theta) dpsi
// With d = 0 this is the Frenet frame at the encoder's point; with d > 0 it needs no curvature
// at the car, only at P, which is what the lane fit gives. On a 1 m radius turn seen 0.4 m
// ahead theta is about -0.4 rad in a steady turn, so the first-order form above would not do.
// kappa is held constant from t_c on: where the road's curvature changes under P between
// frames the estimate is off by the change times the distance since.
//
// On a new frame the anchor is blended (complementary filter):
//   theta_anchor = theta_pred(t_c) + vision_gain * (theta_vision - theta_pred(t_c)),
// with theta_pred(t_c) the old anchor propagated to t_c (the same with lateral_gain for e).
// vision_gain = 1 re-anchors exactly; smaller values average vision noise over frames while
// the IMU carries the fast changes. The first frame, the first after the estimate went stale,
// and every frame while nothing is propagated (use_imu = false or no IMU sample yet: a
// zero-order hold) re-anchor with gain 1. Without encoder samples the distance terms are left
// out. Defaults: vision_gain 0.3 roughly halves the RMS error against holding the last frame
// in the tests (30 Hz and 10 Hz, 0.02 rad vision noise).
// With drift_gain > 0 the innovations also estimate the IMU heading drift (gyro bias) as in an
// alpha-beta filter: drift -= drift_gain * innovation / (t_c - t_c_previous), and propagation
// uses dpsi - drift dt. A good choice is drift_gain = g^2 / (2 - g), g = vision_gain; it pays
// with low vision gains and slow cameras, and adds noise at 30 Hz (off by default).
//
// With angle_gate_rad > 0 a frame whose vision angle lies further than that from the propagated
// heading error is an outlier in the same way (left out for up to gate_max_s).
// With innovation_gate_m > 0 a frame whose distance error lies further than the gate from the
// propagated estimate is an outlier (a lane mix-up of the pipeline: the car itself moves about a
// centimetre between frames) and is left out, until the anchor is gate_max_s old; the frame
// after that is taken as it is (re-acquisition, so a wrong estimate cannot hold forever).
// A jump of about a lane width (set_lane_width, within mixup_band) is a lane mix-up: the
// pipeline took a marking for the other one. It contradicts the propagated state more surely
// than any outlier, so with mixup_max_s > gate_max_s it is held out longer (stats.frames_mixup,
// last_was_mixup() for telemetry).
//
// Signs as in control.hpp: theta = car heading - road heading, positive = rotated left;
// kappa positive = road turns left; e positive = car left of the midline. Headings in rad,
// REP-103 (counter-clockwise from +x). Times on the robot's clock, s; the class never reads a
// clock, allocates only in its constructor and never throws after construction.
#pragma once

#include <cstdint>
#include <vector>

#include "auriga/stack/types.hpp"

namespace auriga::stack {

/// Settings of HeadingFusion.
struct HeadingFusionConfig {
  double vision_gain = 0.3;            // -, (0, 1], complementary gain on the vision angle
  double lateral_gain = 0.3;           // -, (0, 1], same for the vision distance error
  /// s, > 0: both gains follow the time since the previous frame, 1 - exp(-dt / this), so the
  /// blend has one time constant whatever the camera rate (a fixed per-frame gain tuned at
  /// 30 Hz corrects a 4 Hz camera's estimate far too slowly); 0: the fixed gains above
  double gain_time_constant_s = 0.0;
  double drift_gain = 0.0;             // -, [0, 1], beta of the IMU drift estimate (0 = off)
  double max_drift_radps = 0.1;        // rad/s, clamp of the IMU drift estimate
  double max_age_s = 0.5;              // s, estimate invalid when its anchoring frame is older
  int history_size = 256;              // samples kept per sensor (2.56 s of a 100 Hz IMU)
  double max_extrapolation_s = 0.05;   // s, beyond the newest sample, rates extrapolate this long
  double max_curvature_1pm = 5.0;      // 1/m, |kappa| from the lane fit is clamped to this
  double lever_arm_m = 0.4;            // m, vision's measuring point ahead of the encoder's
                                       // (rear axle); 0.4 m is the controller defaults' design
                                       // point: set it to where the lane fit is evaluated
  bool use_imu = true;                 // false: zero-order hold of the latest vision values
  /// m, > 0: a frame whose distance error is further than this from the propagated estimate is
  /// an outlier (the lane pipeline took the neighbouring lane or the road's edge for the lane: a
  /// jump of about a lane width, where the car moves a centimetre between frames) and is left
  /// out while the estimate is propagated and its anchor younger than `gate_max_s`; the first
  /// frame after that is taken whatever its innovation (re-acquisition). 0: no gate.
  double innovation_gate_m = 0.0;
  /// rad, > 0: a frame whose vision angle is further than this from the propagated heading
  /// error is an outlier too (a fit bent the wrong way on a curve in glare: between 30 Hz frames
  /// the IMU carries the heading to within a few hundredths of a radian), left out as above
  /// (gate_max_s). 0: no angle gate.
  double angle_gate_rad = 0.0;
  double gate_max_s = 0.3;             // s, longest run of gated frames before re-acquiring
  /// s, > gate_max_s: a gated frame whose innovation is about a lane width (within
  /// `mixup_band` of it, the width set by set_lane_width) is a lane mix-up, contradicting the
  /// propagated state, and is left out until the anchor is this old (and the estimate valid,
  /// `max_age_s`); 0: mix-ups are gated like any outlier (gate_max_s)
  double mixup_max_s = 0.0;
  double mixup_band = 0.35;            // -, |innovation / lane width - 1| below this is a mix-up
};

/// Throws std::invalid_argument "fusion.field = value: rule" for the first broken rule.
void validate(const HeadingFusionConfig& c);

template <class Ar>
void fields(Ar& ar, HeadingFusionConfig& c) {
  ar("vision_gain", c.vision_gain, "", 0.001, 1.0,
     "complementary gain of a new vision angle (1 = re-anchor on every frame)");
  ar("lateral_gain", c.lateral_gain, "", 0.001, 1.0,
     "complementary gain of a new vision distance error");
  ar("gain_time_constant_s", c.gain_time_constant_s, "s", 0.0, 10.0,
     "> 0: gains 1 - exp(-dt / this) from the time between frames (0 = the fixed gains)");
  ar("drift_gain", c.drift_gain, "", 0.0, 1.0,
     "gain of the IMU heading drift estimate from the vision innovations (0 = off)");
  ar("max_drift_radps", c.max_drift_radps, "rad/s", 0.0, 1.0, "clamp of the drift estimate");
  ar("max_age_s", c.max_age_s, "s", 0.01, 10.0, "estimate invalid beyond this frame age");
  ar("history_size", c.history_size, "", 8, 100000, "IMU and encoder samples kept");
  ar("max_extrapolation_s", c.max_extrapolation_s, "s", 0.0, 1.0,
     "how long past the newest sample the rates are extrapolated");
  ar("max_curvature_1pm", c.max_curvature_1pm, "1/m", 0.0, 100.0, "clamp of |kappa| from vision");
  ar("lever_arm_m", c.lever_arm_m, "m", -2.0, 2.0,
     "vision's distance-error point ahead of the encoder's reference point");
  ar("use_imu", c.use_imu, "", 0, 1, "propagate with IMU and encoder between frames");
  ar("innovation_gate_m", c.innovation_gate_m, "m", 0.0, 10.0,
     "frames whose distance error jumps further than this from the estimate are left out (0 = off)");
  ar("angle_gate_rad", c.angle_gate_rad, "rad", 0.0, 3.2,
     "frames whose vision angle jumps further than this from the estimate are left out (0 = off)");
  ar("gate_max_s", c.gate_max_s, "s", 0.0, 10.0, "longest run of gated frames before re-acquiring");
  ar("mixup_max_s", c.mixup_max_s, "s", 0.0, 10.0,
     "a lane-width jump (a mix-up) is left out until the anchor is this old (0 = as any outlier)");
  ar("mixup_band", c.mixup_band, "", 0.01, 0.9, "innovation within this fraction of a lane width is a mix-up");
}

/// The fused heading error at a time.
struct HeadingEstimate {
  double theta_rad = 0.0;  // car heading - road heading, positive = rotated left
  double drift_radps = 0.0; // IMU heading drift removed in the propagation (0 unless estimated)
  bool valid = false;      // an anchoring frame exists, is <= max_age_s old and in the history
  double age_s = 0.0;      // s, time since the anchoring frame's capture stamp
  bool propagated = false; // IMU (and encoder) propagation was applied; false = held value
};

/// The fused distance error at a time (separate from the heading estimate).
struct LateralEstimate {
  double offset_m = 0.0;   // car offset from the midline, positive = left
  bool valid = false;      // as in HeadingEstimate
  double age_s = 0.0;      // s
  bool propagated = false; // as in HeadingEstimate
};

/// Counters for telemetry.
struct HeadingFusionStats {
  std::uint64_t frames_used = 0;       // vision frames that re-anchored or blended
  std::uint64_t frames_rejected = 0;   // invalid, non-finite, out of order or out of history
  std::uint64_t frames_gated = 0;      // valid frames left out by the innovation gate
  std::uint64_t frames_mixup = 0;      // of those, lane-width jumps (mix-ups, held up to mixup_max_s)
  std::uint64_t samples_rejected = 0;  // IMU/encoder samples non-finite or not newer than the last
};

/// Multi-rate fusion of vision angle/distance with IMU heading and encoder distance.
class HeadingFusion {
 public:
  /// Throws std::invalid_argument when the config fails validate() (load time, not per frame).
  explicit HeadingFusion(const HeadingFusionConfig& config = {});

  /// Samples must come in stamp order per sensor; older or equal stamps are ignored.
  void on_imu(const ImuSample& s);
  void on_encoder(const EncoderSample& s);

  /// A processed frame: capture stamp, angle error (rad), road curvature at the car (1/m),
  /// and whether the lane fit is usable. Returns true when the frame was used.
  bool on_vision(Seconds stamp_s, double angle_rad, double curvature_1pm, bool valid);
  /// Same, with the frame's distance error (m) for the lateral estimate.
  bool on_vision(Seconds stamp_s, double angle_rad, double curvature_1pm, bool valid,
                 double distance_m);

  /// The lane width (m, centre to centre) that a mix-up jumps by; <= 0: no mix-up rule.
  void set_lane_width(double lane_width_m) { lane_width_m_ = lane_width_m; }
  /// Whether the last frame given to on_vision was left out as a lane mix-up.
  bool last_was_mixup() const { return last_mixup_; }
  /// Odometry between two stamps: encoder distance and IMU heading change (rad, left +),
  /// interpolated in the histories; false when they do not cover [t0, t1].
  bool odometry_between(Seconds t0, Seconds t1, double* distance_m, double* heading_rad) const;

  /// Heading error at time t (normally now, >= the newest samples).
  HeadingEstimate estimate(Seconds t) const;
  /// Distance error at time t; valid only once a frame with a distance error was received.
  LateralEstimate lateral_estimate(Seconds t) const;

  /// Forgets samples and anchors.
  void reset();

  const HeadingFusionStats& stats() const { return stats_; }
  const HeadingFusionConfig& config() const { return config_; }

 private:
  struct Sample {
    double t = 0.0;
    double value = 0.0;  // unwrapped heading (rad) or distance (m)
    double rate = 0.0;   // yaw rate (rad/s) or speed (m/s)
  };
  // fixed-capacity ring of samples in stamp order
  class History {
   public:
    explicit History(int capacity);
    void push(const Sample& s);
    void clear() { count_ = 0; head_ = 0; }
    int size() const { return count_; }
    const Sample& at(int i) const;  // 0 = oldest
    const Sample& newest() const { return at(count_ - 1); }
    // value at t: interpolated inside, rate-extrapolated past the newest (at most max_extra_s),
    // false before the oldest or when empty
    bool value_at(double t, double max_extra_s, double& out) const;
    // index of the first sample with stamp > t (size() if none)
    int upper_bound(double t) const;

   private:
    std::vector<Sample> buf_;
    int head_ = 0;   // index of the oldest
    int count_ = 0;
  };
  struct Anchor {
    bool set = false;
    double t = 0.0;       // capture stamp of the anchoring frame
    double theta = 0.0;   // heading error at t
    double kappa = 0.0;   // road curvature used from t on
    double drift = 0.0;   // estimated IMU heading drift, rad/s
    bool has_offset = false;    // a distance error was received and is carried
    double offset = 0.0;        // distance error at t
    double offset_stamp = 0.0;  // capture stamp of the last frame with a distance error
  };

  // heading error and offset at t propagated from the anchor; false when the history does not
  // cover [a.t, t]
  bool propagate(const Anchor& a, double t, double& theta, double& e) const;
  bool can_propagate() const;

  HeadingFusionConfig config_;
  History imu_;
  History encoder_;
  bool imu_seen_ = false;
  double last_raw_heading_ = 0.0;
  double unwrapped_heading_ = 0.0;
  Anchor anchor_;
  HeadingFusionStats stats_;
  double lane_width_m_ = 0.0;
  bool last_mixup_ = false;
};

}  // namespace auriga::stack
