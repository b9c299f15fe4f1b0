#include "auriga/sim/faults.hpp"

#include <cstdio>

#include "auriga/sim/scheduler.hpp"
#include "config_check.hpp"

namespace auriga::sim {

namespace {
// streams of their own: turning a fault on changes no sensor noise
enum Stream : std::uint64_t { kCameraFaults = 1000, kImuFaults = 1001, kEncoderFaults = 1002, kRangeFaults = 1100 };

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
}  // namespace

void validate(const FaultsConfig& c, std::string_view s) {
  using detail::join;
  using detail::require_ge;
  using detail::require_in;
  const std::string cam = join(s, "camera"), imu = join(s, "imu"), enc = join(s, "encoder"), rng = join(s, "range");
  require_in(cam, "drop_probability", c.camera.drop_probability, 0.0, 1.0);
  require_in(cam, "burst_probability", c.camera.burst_probability, 0.0, 1.0);
  require_ge(cam, "burst_frames", c.camera.burst_frames, 1);
  require_in(cam, "freeze_probability", c.camera.freeze_probability, 0.0, 1.0);
  require_ge(cam, "freeze_frames", c.camera.freeze_frames, 1);
  require_in(cam, "latency_spike_probability", c.camera.latency_spike_probability, 0.0, 1.0);
  require_in(cam, "latency_spike_s", c.camera.latency_spike_s, 0.0, 10.0);
  require_ge(cam, "blackout_start_s", c.camera.blackout_start_s, 0.0);
  require_ge(cam, "blackout_duration_s", c.camera.blackout_duration_s, 0.0);
  require_in(cam, "exposure_jump_probability", c.camera.exposure_jump_probability, 0.0, 1.0);
  require_in(cam, "exposure_gain_min", c.camera.exposure_gain_min, 0.0, 10.0);
  require_in(cam, "exposure_gain_max", c.camera.exposure_gain_max, 0.0, 10.0);
  if (c.camera.exposure_gain_max < c.camera.exposure_gain_min)
    detail::fail(cam, "exposure_gain_max", c.camera.exposure_gain_max,
                 "must be >= exposure_gain_min = " + detail::num(c.camera.exposure_gain_min));
  require_ge(cam, "exposure_frames", c.camera.exposure_frames, 1);
  require_ge(imu, "bias_start_s", c.imu.bias_start_s, 0.0);
  require_in(imu, "yaw_rate_bias_radps", c.imu.yaw_rate_bias_radps, -10.0, 10.0);
  require_in(imu, "heading_bias_rad", c.imu.heading_bias_rad, -3.2, 3.2);
  require_in(imu, "yaw_rate_bias_drift_radps_per_s", c.imu.yaw_rate_bias_drift_radps_per_s, -1.0, 1.0);
  require_ge(imu, "stuck_start_s", c.imu.stuck_start_s, 0.0);
  require_ge(imu, "stuck_duration_s", c.imu.stuck_duration_s, 0.0);
  require_in(imu, "dropout_probability", c.imu.dropout_probability, 0.0, 1.0);
  require_in(enc, "slip_probability", c.encoder.slip_probability, 0.0, 1.0);
  require_ge(enc, "slip_duration_s", c.encoder.slip_duration_s, 0.0);
  require_in(enc, "slip_factor", c.encoder.slip_factor, 0.0, 100.0);
  require_in(enc, "dropout_probability", c.encoder.dropout_probability, 0.0, 1.0);
  require_in(rng, "dropout_probability", c.range.dropout_probability, 0.0, 1.0);
  require_in(rng, "spike_probability", c.range.spike_probability, 0.0, 1.0);
  require_ge(rng, "stuck_start_s", c.range.stuck_start_s, 0.0);
  require_ge(rng, "stuck_duration_s", c.range.stuck_duration_s, 0.0);
}

SensorFaults::SensorFaults(const FaultsConfig& config, std::size_t range_sensors, std::uint64_t seed)
    : c_(config),
      camera_rng_(derive_seed(seed, kCameraFaults)),
      imu_rng_(derive_seed(seed, kImuFaults)),
      encoder_rng_(derive_seed(seed, kEncoderFaults)),
      last_range_(range_sensors),
      range_stuck_(range_sensors, false) {
  validate(c_);
  for (std::size_t i = 0; i < range_sensors; ++i) range_rng_.emplace_back(derive_seed(seed, kRangeFaults + i));
}

bool SensorFaults::draw(std::mt19937_64& rng, double p) {
  if (p <= 0.0) return false;  // no draw: a fault that is off uses no random numbers
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng) < p;
}

std::vector<std::string> SensorFaults::take_events() {
  std::vector<std::string> out;
  out.swap(events_);
  return out;
}

CameraFate SensorFaults::camera(double t) {
  const CameraFaultsConfig& c = c_.camera;
  CameraFate f;
  // exposure: a jump holds for exposure_frames frames
  if (exposure_left_ > 0 && --exposure_left_ == 0) {
    gain_ = 1.0;
    event("fault:camera_exposure_end");
  }
  if (draw(camera_rng_, c.exposure_jump_probability)) {
    gain_ = std::uniform_real_distribution<double>(c.exposure_gain_min, c.exposure_gain_max)(camera_rng_);
    exposure_left_ = c.exposure_frames;
    event("fault:camera_exposure:" + fmt("%.3f", gain_));
  }
  f.exposure_gain = gain_;

  const bool blackout = in(t, c.blackout_start_s, c.blackout_duration_s);
  if (blackout != in_blackout_) event(blackout ? "fault:camera_blackout_start" : "fault:camera_blackout_end");
  in_blackout_ = blackout;
  if (burst_left_ == 0 && draw(camera_rng_, c.burst_probability)) {
    burst_left_ = c.burst_frames;
    event("fault:camera_burst:" + std::to_string(c.burst_frames));
  }
  const bool dropped = draw(camera_rng_, c.drop_probability);
  if (blackout) {
    f.delivered = false;
  } else if (burst_left_ > 0) {
    f.delivered = false;
  } else if (dropped) {
    f.delivered = false;
    event("fault:camera_drop");
  }
  if (burst_left_ > 0) --burst_left_;

  if (freeze_left_ > 0) {
    --freeze_left_;
    f.frozen = true;
  } else if (draw(camera_rng_, c.freeze_probability)) {
    freeze_left_ = c.freeze_frames - 1;
    f.frozen = true;
    event("fault:camera_freeze");
  }
  if (draw(camera_rng_, c.latency_spike_probability)) {
    f.extra_latency_s = c.latency_spike_s;
    if (f.delivered) event("fault:camera_latency:" + fmt("%.3f", c.latency_spike_s));
  }
  return f;
}

bool SensorFaults::imu(double t, stack::ImuSample& s) {
  const ImuFaultsConfig& c = c_.imu;
  const bool biased = (c.yaw_rate_bias_radps != 0.0 || c.heading_bias_rad != 0.0 ||
                       c.yaw_rate_bias_drift_radps_per_s != 0.0) &&
                      t >= c.bias_start_s;
  if (biased && !imu_biased_) event("fault:imu_bias_start");
  imu_biased_ = biased;
  if (biased) {
    const double since = t - c.bias_start_s;
    s.yaw_rate_radps += c.yaw_rate_bias_radps + c.yaw_rate_bias_drift_radps_per_s * since;
    // the heading integrates the drifting rate bias: b t + d t^2 / 2
    s.heading_rad += c.heading_bias_rad + c.yaw_rate_bias_radps * since +
                     0.5 * c.yaw_rate_bias_drift_radps_per_s * since * since;
  }
  const bool stuck = in(t, c.stuck_start_s, c.stuck_duration_s);
  if (stuck != imu_stuck_) event(stuck ? "fault:imu_stuck_start" : "fault:imu_stuck_end");
  imu_stuck_ = stuck;
  if (stuck && have_imu_) {
    const double stamp = s.stamp_s;
    s = last_imu_;
    s.stamp_s = stamp;
  }
  if (draw(imu_rng_, c.dropout_probability)) {
    event("fault:imu_dropout");
    return false;
  }
  last_imu_ = s;
  have_imu_ = true;
  return true;
}

bool SensorFaults::encoder(double t, stack::EncoderSample& s) {
  const EncoderFaultsConfig& c = c_.encoder;
  const double step = have_encoder_ ? s.distance_m - last_true_distance_m_ : 0.0;
  last_true_distance_m_ = s.distance_m;
  have_encoder_ = true;
  if (t >= slip_until_s_ && draw(encoder_rng_, c.slip_probability)) {
    slip_until_s_ = t + c.slip_duration_s;
    event("fault:encoder_slip");
  }
  const bool slipping = t < slip_until_s_;
  if (slipping) {
    slip_extra_m_ += (c.slip_factor - 1.0) * step;
    s.speed_mps *= c.slip_factor;
  }
  s.distance_m += slip_extra_m_;
  if (draw(encoder_rng_, c.dropout_probability)) {
    event("fault:encoder_dropout");
    return false;
  }
  return true;
}

bool SensorFaults::range(double t, stack::RangeSample& s, double min_m, double max_m) {
  const RangeFaultsConfig& c = c_.range;
  const std::size_t i = static_cast<std::size_t>(s.sensor);
  if (i >= range_rng_.size()) return true;
  const std::string who = ":s" + std::to_string(s.sensor);
  const bool stuck = in(t, c.stuck_start_s, c.stuck_duration_s);
  if (stuck != range_stuck_[i]) event((stuck ? "fault:tof_stuck_start" : "fault:tof_stuck_end") + who);
  range_stuck_[i] = stuck;
  if (stuck && last_range_[i]) {
    const double stamp = s.stamp_s;
    s = *last_range_[i];
    s.stamp_s = stamp;
  } else if (draw(range_rng_[i], c.spike_probability)) {
    s.range_m = std::uniform_real_distribution<double>(min_m, max_m)(range_rng_[i]);
    s.valid = true;
    event("fault:tof_spike" + who);
  }
  if (draw(range_rng_[i], c.dropout_probability)) {
    event("fault:tof_dropout" + who);
    return false;
  }
  last_range_[i] = s;
  return true;
}

}  // namespace auriga::sim
