#include "auriga/stack/heading_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "check.hpp"

namespace auriga::stack {

namespace {

void check_range(const char* field, double value, double lo, double hi) {
  detail::check_range(std::string("fusion.") + field, value, lo, hi);
}

double wrap_pi(double a) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, two_pi);
  if (a < 0.0) a += two_pi;
  return a - std::numbers::pi;
}

}  // namespace

void validate(const HeadingFusionConfig& c) {
  check_range("vision_gain", c.vision_gain, 0.001, 1.0);
  check_range("lateral_gain", c.lateral_gain, 0.001, 1.0);
  check_range("gain_time_constant_s", c.gain_time_constant_s, 0.0, 10.0);
  check_range("drift_gain", c.drift_gain, 0.0, 1.0);
  check_range("max_drift_radps", c.max_drift_radps, 0.0, 1.0);
  check_range("max_age_s", c.max_age_s, 0.01, 10.0);
  check_range("history_size", c.history_size, 8, 100000);
  check_range("max_extrapolation_s", c.max_extrapolation_s, 0.0, 1.0);
  check_range("max_curvature_1pm", c.max_curvature_1pm, 0.0, 100.0);
  check_range("lever_arm_m", c.lever_arm_m, -2.0, 2.0);
  check_range("innovation_gate_m", c.innovation_gate_m, 0.0, 10.0);
  check_range("angle_gate_rad", c.angle_gate_rad, 0.0, 3.2);
  check_range("gate_max_s", c.gate_max_s, 0.0, 10.0);
  check_range("mixup_max_s", c.mixup_max_s, 0.0, 10.0);
  check_range("mixup_band", c.mixup_band, 0.01, 0.9);
}

// ---- History ----

HeadingFusion::History::History(int capacity)
    : buf_(static_cast<std::size_t>(std::max(capacity, 2))) {}

void HeadingFusion::History::push(const Sample& s) {
  const int cap = static_cast<int>(buf_.size());
  if (count_ < cap) {
    buf_[static_cast<std::size_t>((head_ + count_) % cap)] = s;
    ++count_;
  } else {
    buf_[static_cast<std::size_t>(head_)] = s;
    head_ = (head_ + 1) % cap;
  }
}

const HeadingFusion::Sample& HeadingFusion::History::at(int i) const {
  const int cap = static_cast<int>(buf_.size());
  return buf_[static_cast<std::size_t>((head_ + i) % cap)];
}

int HeadingFusion::History::upper_bound(double t) const {
  int lo = 0, hi = count_;
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (at(mid).t > t) hi = mid; else lo = mid + 1;
  }
  return lo;
}

bool HeadingFusion::History::value_at(double t, double max_extra_s, double& out) const {
  if (count_ == 0) return false;
  const Sample& last = newest();
  if (t >= last.t) {
    out = last.value + last.rate * std::min(t - last.t, max_extra_s);
    return true;
  }
  if (t < at(0).t) return false;
  const int i = upper_bound(t);  // 1 <= i < count_ here
  const Sample& a = at(i - 1);
  const Sample& b = at(i);
  const double w = (t - a.t) / (b.t - a.t);
  out = a.value + w * (b.value - a.value);
  return true;
}

// ---- HeadingFusion ----

HeadingFusion::HeadingFusion(const HeadingFusionConfig& config)
    : config_(config), imu_(config.history_size), encoder_(config.history_size) {
  validate(config_);
}

void HeadingFusion::reset() {
  imu_.clear();
  encoder_.clear();
  imu_seen_ = false;
  last_raw_heading_ = 0.0;
  unwrapped_heading_ = 0.0;
  anchor_ = Anchor{};
  stats_ = HeadingFusionStats{};
  last_mixup_ = false;
}

void HeadingFusion::on_imu(const ImuSample& s) {
  if (!std::isfinite(s.stamp_s) || !std::isfinite(s.heading_rad) ||
      !std::isfinite(s.yaw_rate_radps) || (imu_.size() > 0 && s.stamp_s <= imu_.newest().t)) {
    ++stats_.samples_rejected;
    return;
  }
  // the compass wraps at +-pi; the history keeps a continuous heading
  if (!imu_seen_) {
    unwrapped_heading_ = s.heading_rad;
    imu_seen_ = true;
  } else {
    unwrapped_heading_ += wrap_pi(s.heading_rad - last_raw_heading_);
  }
  last_raw_heading_ = s.heading_rad;
  imu_.push({s.stamp_s, unwrapped_heading_, s.yaw_rate_radps});
}

void HeadingFusion::on_encoder(const EncoderSample& s) {
  if (!std::isfinite(s.stamp_s) || !std::isfinite(s.distance_m) || !std::isfinite(s.speed_mps) ||
      (encoder_.size() > 0 && s.stamp_s <= encoder_.newest().t)) {
    ++stats_.samples_rejected;
    return;
  }
  encoder_.push({s.stamp_s, s.distance_m, s.speed_mps});
}

bool HeadingFusion::can_propagate() const { return config_.use_imu && imu_.size() > 0; }

bool HeadingFusion::propagate(const Anchor& a, double t, double& theta, double& e) const {
  theta = a.theta;
  e = a.offset;
  if (!can_propagate()) return true;
  const double extra = config_.max_extrapolation_s;
  const double d = config_.lever_arm_m;
  const bool with_encoder = encoder_.size() > 0;
  double psi_prev = 0.0, s_prev = 0.0;
  if (!imu_.value_at(a.t, extra, psi_prev)) return false;
  if (with_encoder && !encoder_.value_at(a.t, extra, s_prev)) return false;

  // kinematics of the measuring point P (d ahead of the encoder's point) against the road at
  // P, per heading change dpsi and distance ds of the car:
  //   dtheta = dpsi - kappa (cos(theta) ds - d sin(theta) dpsi) / (1 - kappa e)
  //   de     = sin(theta) ds + d cos(theta) dpsi
  // integrated with the midpoint rule over each interval between IMU samples
  auto rates = [&](double th, double ee, double dpsi, double ds, double& dth, double& de) {
    const double shrink = 1.0 - std::clamp(a.kappa * ee, -0.5, 0.5);
    const double c = std::cos(th), sn = std::sin(th);
    dth = dpsi - a.kappa * (c * ds - d * sn * dpsi) / shrink;
    de = sn * ds + d * c * dpsi;
  };
  double tp = a.t;
  auto advance = [&](double tn) {
    double psi_n = 0.0, s_n = s_prev;
    if (!imu_.value_at(tn, extra, psi_n)) return false;
    if (with_encoder && !encoder_.value_at(tn, extra, s_n)) return false;
    const double dpsi = (psi_n - psi_prev) - a.drift * (tn - tp);
    const double ds = s_n - s_prev;
    double k1t = 0.0, k1e = 0.0, k2t = 0.0, k2e = 0.0;
    rates(theta, e, dpsi, ds, k1t, k1e);
    rates(theta + 0.5 * k1t, e + 0.5 * k1e, dpsi, ds, k2t, k2e);
    theta += k2t;
    e += k2e;
    psi_prev = psi_n;
    s_prev = s_n;
    tp = tn;
    return true;
  };
  // through the IMU samples between a.t and t, in time order either way
  if (t >= a.t) {
    for (int i = imu_.upper_bound(a.t); i < imu_.size() && imu_.at(i).t < t; ++i)
      if (!advance(imu_.at(i).t)) return false;
  } else {
    for (int i = imu_.upper_bound(a.t) - 1; i >= 0 && imu_.at(i).t > t; --i)
      if (!advance(imu_.at(i).t)) return false;
  }
  return advance(t);
}

bool HeadingFusion::on_vision(Seconds stamp_s, double angle_rad, double curvature_1pm, bool valid) {
  return on_vision(stamp_s, angle_rad, curvature_1pm, valid, std::nan(""));
}

bool HeadingFusion::on_vision(Seconds stamp_s, double angle_rad, double curvature_1pm, bool valid,
                              double distance_m) {
  if (!valid || !std::isfinite(stamp_s) || !std::isfinite(angle_rad) ||
      !std::isfinite(curvature_1pm) || (anchor_.set && stamp_s <= anchor_.t)) {
    ++stats_.frames_rejected;
    return false;
  }
  // a frame older than the IMU history could not be propagated to now
  double probe = 0.0;
  if (can_propagate() && !imu_.value_at(stamp_s, config_.max_extrapolation_s, probe)) {
    ++stats_.frames_rejected;
    return false;
  }

  Anchor next;
  next.set = true;
  next.t = stamp_s;
  next.kappa = std::clamp(curvature_1pm, -config_.max_curvature_1pm, config_.max_curvature_1pm);
  next.theta = angle_rad;
  // blending only makes sense against a propagated prediction; a held value is replaced
  const HeadingEstimate before = estimate(stamp_s);
  const LateralEstimate lat_before = lateral_estimate(stamp_s);
  last_mixup_ = false;
  const double jump = std::abs(distance_m - lat_before.offset_m);
  const bool distance_outlier = config_.innovation_gate_m > 0.0 && std::isfinite(distance_m) && lat_before.valid &&
                                lat_before.propagated && jump > config_.innovation_gate_m;
  // a vision angle far off the propagated heading error (a fit bent the wrong way)
  const bool angle_outlier = config_.angle_gate_rad > 0.0 && before.valid && before.propagated &&
                             std::abs(angle_rad - before.theta_rad) > config_.angle_gate_rad;
  if (distance_outlier || angle_outlier) {
    // an outlier: left out while the propagated estimate is young; a distance jump of about a
    // lane width (the pipeline took one marking for the other) for longer
    const bool mixup = distance_outlier && lane_width_m_ > 0.0 && config_.mixup_max_s > config_.gate_max_s &&
                       std::abs(jump / lane_width_m_ - 1.0) < config_.mixup_band;
    const double hold = mixup ? config_.mixup_max_s : config_.gate_max_s;
    if (stamp_s - anchor_.t < hold) {
      ++stats_.frames_gated;
      if (mixup) ++stats_.frames_mixup;
      last_mixup_ = mixup;
      return false;
    }
  }
  // the blend's gains: fixed per frame, or from the time since the previous frame
  double vision_gain = config_.vision_gain, lateral_gain = config_.lateral_gain;
  if (config_.gain_time_constant_s > 0.0 && anchor_.set) {
    vision_gain = lateral_gain = 1.0 - std::exp(-(stamp_s - anchor_.t) / config_.gain_time_constant_s);
  }
  if (before.valid && before.propagated) {
    const double innovation = angle_rad - before.theta_rad;
    next.theta = before.theta_rad + vision_gain * innovation;
    next.drift = anchor_.drift;
    if (config_.drift_gain > 0.0) {
      // the IMU reads high when the prediction runs above vision
      next.drift = std::clamp(anchor_.drift - config_.drift_gain * innovation / (stamp_s - anchor_.t),
                              -config_.max_drift_radps, config_.max_drift_radps);
    }
  } else if (anchor_.set) {
    next.drift = anchor_.drift;  // a stale anchor keeps what was learnt of the drift
  }

  if (std::isfinite(distance_m)) {
    next.has_offset = true;
    next.offset_stamp = stamp_s;
    next.offset = distance_m;
    if (lat_before.valid && lat_before.propagated)
      next.offset = lat_before.offset_m + lateral_gain * (distance_m - lat_before.offset_m);
  } else if (lat_before.valid) {
    // a frame without a distance error carries the propagated offset along
    next.has_offset = true;
    next.offset_stamp = anchor_.offset_stamp;
    next.offset = lat_before.offset_m;
  }
  anchor_ = next;
  ++stats_.frames_used;
  return true;
}

bool HeadingFusion::odometry_between(Seconds t0, Seconds t1, double* distance_m, double* heading_rad) const {
  double psi0 = 0.0, psi1 = 0.0, s0 = 0.0, s1 = 0.0;
  const double extra = config_.max_extrapolation_s;
  if (!imu_.value_at(t0, extra, psi0) || !imu_.value_at(t1, extra, psi1)) return false;
  if (!encoder_.value_at(t0, extra, s0) || !encoder_.value_at(t1, extra, s1)) return false;
  *distance_m = s1 - s0;
  *heading_rad = (psi1 - psi0) - anchor_.drift * (t1 - t0);
  return true;
}

HeadingEstimate HeadingFusion::estimate(Seconds t) const {
  HeadingEstimate out;
  if (!anchor_.set || !std::isfinite(t)) return out;
  out.age_s = t - anchor_.t;
  double theta = anchor_.theta, e = anchor_.offset;
  const bool covered = propagate(anchor_, t, theta, e);
  out.propagated = covered && can_propagate();
  out.theta_rad = covered ? theta : anchor_.theta;
  out.drift_radps = out.propagated ? anchor_.drift : 0.0;
  out.valid = covered && out.age_s <= config_.max_age_s;
  return out;
}

LateralEstimate HeadingFusion::lateral_estimate(Seconds t) const {
  LateralEstimate out;
  if (!anchor_.set || !anchor_.has_offset || !std::isfinite(t)) return out;
  out.age_s = t - anchor_.offset_stamp;
  double theta = anchor_.theta, e = anchor_.offset;
  const bool covered = propagate(anchor_, t, theta, e);
  out.propagated = covered && can_propagate() && encoder_.size() > 0;
  out.offset_m = covered ? e : anchor_.offset;
  out.valid = covered && out.age_s <= config_.max_age_s && t - anchor_.t <= config_.max_age_s;
  return out;
}

}  // namespace auriga::stack
