#include "auriga/stack/heading_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace auriga::stack {

namespace {

[[noreturn]] void fail(const char* field, double value, const char* rule) {
  std::ostringstream os;
  os << "fusion." << field << " = " << value << ": " << rule;
  throw std::invalid_argument(os.str());
}

void check_range(const char* field, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream rule;
    rule << "must be in [" << lo << ", " << hi << "]";
    fail(field, value, rule.str().c_str());
  }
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
  check_range("drift_gain", c.drift_gain, 0.0, 1.0);
  check_range("max_drift_radps", c.max_drift_radps, 0.0, 1.0);
  check_range("max_age_s", c.max_age_s, 0.01, 10.0);
  check_range("history_size", c.history_size, 8, 100000);
  check_range("max_extrapolation_s", c.max_extrapolation_s, 0.0, 1.0);
  check_range("max_curvature_1pm", c.max_curvature_1pm, 0.0, 100.0);
  check_range("lever_arm_m", c.lever_arm_m, -2.0, 2.0);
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
  lateral_ = LateralAnchor{};
  stats_ = HeadingFusionStats{};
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

bool HeadingFusion::propagate_theta(const Anchor& a, double t, double& theta) const {
  if (!can_propagate()) {
    theta = a.theta;
    return true;
  }
  const double extra = config_.max_extrapolation_s;
  double psi_t = 0.0, psi_a = 0.0;
  if (!imu_.value_at(t, extra, psi_t) || !imu_.value_at(a.t, extra, psi_a)) return false;
  theta = a.theta + (psi_t - psi_a) - a.drift * (t - a.t);
  // the road turns by kappa per metre travelled; without any encoder sample that part is
  // unknown and left out, with samples that do not reach back to a.t the estimate is not covered
  if (encoder_.size() == 0) return true;
  double s_t = 0.0, s_a = 0.0;
  if (!encoder_.value_at(t, extra, s_t) || !encoder_.value_at(a.t, extra, s_a)) return false;
  theta -= a.kappa * (s_t - s_a);
  return true;
}

bool HeadingFusion::propagate_lateral(const LateralAnchor& la, const Anchor& a, double t,
                                      double& e) const {
  e = la.offset;
  if (!can_propagate() || encoder_.size() == 0) return true;
  const double extra = config_.max_extrapolation_s;
  // integral of sin(theta) ds, piecewise between encoder samples, theta at each midpoint
  const double t0 = std::min(la.t, t);
  const double t1 = std::max(la.t, t);
  double s_prev = 0.0;
  if (!encoder_.value_at(t0, extra, s_prev)) return false;
  double tp = t0;
  double integral = 0.0;
  for (int i = encoder_.upper_bound(t0); ; ++i) {
    const bool last = i >= encoder_.size() || encoder_.at(i).t >= t1;
    const double tn = last ? t1 : encoder_.at(i).t;
    double s_next = 0.0;
    if (!encoder_.value_at(tn, extra, s_next)) return false;
    double theta_mid = 0.0;
    if (!propagate_theta(a, 0.5 * (tp + tn), theta_mid)) return false;
    // theta is taken against the road at the measuring point, lever_arm_m ahead, where the
    // road has turned by kappa * lever_arm_m more than at the car
    integral += std::sin(theta_mid + a.kappa * config_.lever_arm_m) * (s_next - s_prev);
    s_prev = s_next;
    tp = tn;
    if (last) break;
  }
  if (t < la.t) integral = -integral;
  e += integral;
  if (config_.lever_arm_m != 0.0) {
    double theta_t = 0.0, theta_a = 0.0;
    if (!propagate_theta(a, t, theta_t) || !propagate_theta(a, la.t, theta_a)) return false;
    e += config_.lever_arm_m * (std::sin(theta_t) - std::sin(theta_a));
  }
  return true;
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
  if (before.valid && before.propagated) {
    const double innovation = angle_rad - before.theta_rad;
    next.theta = before.theta_rad + config_.vision_gain * innovation;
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
    LateralAnchor la;
    la.set = true;
    la.t = stamp_s;
    la.offset = distance_m;
    const LateralEstimate lat_before = lateral_estimate(stamp_s);
    if (lat_before.valid && lat_before.propagated)
      la.offset = lat_before.offset_m + config_.lateral_gain * (distance_m - lat_before.offset_m);
    lateral_ = la;
  }
  anchor_ = next;
  ++stats_.frames_used;
  return true;
}

HeadingEstimate HeadingFusion::estimate(Seconds t) const {
  HeadingEstimate out;
  if (!anchor_.set || !std::isfinite(t)) return out;
  out.age_s = t - anchor_.t;
  out.propagated = can_propagate();
  double theta = anchor_.theta;
  const bool covered = propagate_theta(anchor_, t, theta);
  out.theta_rad = covered ? theta : anchor_.theta;
  out.drift_radps = out.propagated ? anchor_.drift : 0.0;
  out.valid = covered && out.age_s <= config_.max_age_s;
  if (!covered) out.propagated = false;
  return out;
}

LateralEstimate HeadingFusion::lateral_estimate(Seconds t) const {
  LateralEstimate out;
  if (!lateral_.set || !anchor_.set || !std::isfinite(t)) return out;
  out.age_s = t - lateral_.t;
  out.propagated = can_propagate() && encoder_.size() > 0;
  double e = lateral_.offset;
  const bool covered = propagate_lateral(lateral_, anchor_, t, e);
  out.offset_m = covered ? e : lateral_.offset;
  out.valid = covered && out.age_s <= config_.max_age_s && t - anchor_.t <= config_.max_age_s;
  if (!covered) out.propagated = false;
  return out;
}

}  // namespace auriga::stack
