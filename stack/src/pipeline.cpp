#include "auriga/stack/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "check.hpp"

namespace auriga::stack {

void validate(const FailsafeConfig& c) {
  if (!(c.lost_timeout_s > 0.0)) detail::fail("failsafe.lost_timeout_s", c.lost_timeout_s, "must be > 0");
  if (!(c.decel_mps2 > 0.0)) detail::fail("failsafe.decel_mps2", c.decel_mps2, "must be > 0");
}

void validate(const PipelineConfig& c) {
  validate(c.lanes);
  validate(c.controller);
  validate(c.fusion);
  validate(c.failsafe);
  validate(c.signs);
  validate(c.behaviour);
  validate(c.parking);
  if (!(c.cruise_speed_mps >= 0.0)) detail::fail("stack.cruise_speed_mps", c.cruise_speed_mps, "must be >= 0");
}

const char* to_string(DriveState s) {
  switch (s) {
    case DriveState::Waiting: return "waiting";
    case DriveState::Drive: return "drive";
    case DriveState::Failsafe: return "failsafe";
    case DriveState::Stopped: return "stopped";
  }
  return "?";
}

Pipeline::Pipeline(const PipelineConfig& config)
    : config_(config),
      lanes_(config.lanes),
      fusion_(config.fusion),
      controller_(config.controller),
      behaviour_(config.behaviour),
      marks_(config.behaviour.marks),
      obstacle_(config.behaviour.camera_obstacle, lanes_.preprocessor()),
      parking_(config.parking) {
  validate(config.signs);
  if (config.signs.enabled) {
    signs_ = make_sign_detector(config.signs);
    for (const auto& n : signs_->class_names()) sign_class_of_model_.push_back(sign_class_id(n));
    if (!config.signs.distance.file.empty()) {
      distance_ = load_sign_distance(config.signs.distance.file);
      have_distance_ = true;
    }
  }
  fusion_.set_lane_width(config_.lanes.fit.lane_width_m);
}

void Pipeline::set_lane_geometry(const LaneGeometry& geometry) {
  lanes_.set_lane_geometry(geometry);
  config_.lanes = lanes_.config();
  fusion_.set_lane_width(geometry.lane_width_m);
}

void Pipeline::reset() {
  fusion_.reset();
  controller_.reset();
  telemetry_ = Telemetry{};
  pending_events_.clear();
  ranges_.clear();
  stepped_ = false;
  ever_valid_ = false;
  last_valid_lane_t_ = 0.0;
  wanted_speed_ = 0.0;
  encoder_speed_ = 0.0;
  last_signs_stamp_ = -1e300;
  have_frame_ = false;
  lanes_.reset_identity();
  behaviour_.reset();
  odometry_m_ = 0.0;
  odometry_stamp_ = 0.0;
  parking_.reset();
  parking_request_ = false;
  parking_owned_ = false;
}

void Pipeline::request_parking(double sign_distance_m, Seconds stamp_s) {
  parking_request_ = true;
  parking_request_distance_m_ = sign_distance_m;
  parking_request_stamp_ = stamp_s;
}

void Pipeline::on_camera(Seconds capture_stamp_s, const cv::Mat& frame_bgr) {
  on_camera_lanes(capture_stamp_s, frame_bgr);
  on_camera_signs(capture_stamp_s, frame_bgr);
}

bool Pipeline::on_camera_signs(Seconds capture_stamp_s, const cv::Mat& frame_bgr) {
  if (!signs_) return false;
  // due once per period; half a frame of slack so a 30 Hz camera gives a steady 10 Hz
  const double period = 1.0 / config_.signs.rate_hz;
  if (capture_stamp_s - last_signs_stamp_ < period - 1e-6) return false;
  last_signs_stamp_ = capture_stamp_s;
  Telemetry& tm = telemetry_;
  ++tm.sign_frames;
  tm.signs_stamp_s = capture_stamp_s;
  tm.signs.clear();
  for (SignDetection d : signs_->detect(frame_bgr, capture_stamp_s)) {
    const int cls = d.class_id >= 0 && d.class_id < static_cast<int>(sign_class_of_model_.size())
                        ? sign_class_of_model_[static_cast<std::size_t>(d.class_id)]
                        : -1;
    if (cls < 0) continue;
    d.class_id = cls;
    if (have_distance_) estimate_distance(distance_, frame_bgr.size(), d);
    SignObservation o;
    o.stamp_s = capture_stamp_s;
    o.class_id = cls;
    o.score = d.score;
    o.box = d.box;
    o.has_distance = d.has_distance;
    o.distance_m = d.distance_m;
    o.lateral_m = d.lateral_m;
    tm.signs.push_back(o);
    if (config_.parking.enabled && !config_.behaviour.enabled && cls == static_cast<int>(SignClass::Parking) && o.has_distance &&
        o.distance_m <= config_.parking.trigger_distance_m && !parking_.active())
      request_parking(o.distance_m, capture_stamp_s);
  }
  if (config_.behaviour.enabled) behaviour_.on_signs(tm.signs, odometry_at(capture_stamp_s));
  return true;
}

void Pipeline::on_camera_lanes(Seconds capture_stamp_s, const cv::Mat& frame_bgr) {
  // the car's motion since the previous frame, for the lanes' identity
  LaneMotion motion;
  if (have_frame_)
    motion.valid = fusion_.odometry_between(last_frame_stamp_, capture_stamp_s, &motion.distance_m, &motion.heading_rad);
  last_frame_stamp_ = capture_stamp_s;
  have_frame_ = true;
  Telemetry& tm = telemetry_;
  const bool marks_on = config_.behaviour.enabled && config_.behaviour.marks.enabled;
  tm.marks = RoadMarks{};
  LaneEstimate est;
  if (marks_on && frame_bgr.size() == lanes_.preprocessor().image_size() && frame_bgr.dims == 2 &&
      frame_bgr.depth() == CV_8U && (frame_bgr.channels() == 1 || frame_bgr.channels() == 3)) {
    // the lane pipeline's two stages with the road marks between them: a zebra's stripes are
    // cleared before the trackers look for the markings
    try {
      lanes_.run_preprocess(frame_bgr);
      cv::Mat binary = lanes_.result().binary;  // a header on the pipeline's own image
      const BirdsEye& g = lanes_.preprocessor().birds_eye();
      tm.marks = marks_.detect(binary, g);
      if (config_.behaviour.marks.mask_zebra) marks_.mask_zebra(binary, g, tm.marks);
      lanes_.run_tracking(motion);
      est = lanes_.result().estimate;
    } catch (...) {
      est = LaneEstimate{};
      est.quality = LaneQuality::BadInput;
    }
  } else {
    est = lanes_.process(frame_bgr, motion).estimate;
    if (marks_on) tm.marks = marks_.detect(lanes_.result().binary, lanes_.preprocessor().birds_eye());
  }
  ++tm.frames;
  tm.vision_stamp_s = capture_stamp_s;
  tm.lane_quality = est.quality;
  tm.lane_valid = est.valid;
  double curvature = 0.0, distance = est.distance_error_m, angle = est.angle_error_rad;
  if (est.valid) {
    // read the errors where asked: the path's offset and direction there, in the sign
    // convention of LaneEstimate (car left of the path / rotated left of it is positive)
    const double x = config_.measure_at_x_m >= 0.0 ? config_.measure_at_x_m : est.x_eval_m;
    const double slope = est.path.slope(x);
    if (config_.measure_at_x_m >= 0.0) {
      distance = -est.path.y(x);
      angle = -std::atan(slope);
    }
    // curvature of the path y(x); y left and x forward, so a path bending left (c2 > 0)
    // is a positive, left-turning curvature
    curvature = est.path.curvature(x);
    ++tm.frames_valid;
    last_valid_lane_t_ = capture_stamp_s;
    ever_valid_ = true;
    tm.vision_distance_m = distance;
    tm.vision_angle_rad = angle;
  }
  tm.vision_curvature_1pm = curvature;
  tm.lane_relabelled = est.relabelled;
  if (est.relabelled > 0) ++tm.frames_relabelled;
  fusion_.on_vision(capture_stamp_s, angle, curvature, est.valid, distance);
  tm.vision_mixup = fusion_.last_was_mixup();
  // a frame the fusion holds out as a mix-up does not teach the lanes' memory
  if (tm.vision_mixup) lanes_.reject_last_frame();
  tm.frames_mixup = fusion_.stats().frames_mixup;
  // the bird's-eye cues of the behaviour: stop lines and zebras in the lane ahead
  if (marks_on) {
    // the bird's-eye x is the vehicle frame's: the camera sits mount.x_m ahead of its origin
    const double cam_x = config_.lanes.preprocess.camera.mount.x_m;
    const double odo = odometry_at(capture_stamp_s);
    if (tm.marks.stop_line) behaviour_.on_stop_line(capture_stamp_s, tm.marks.stop_line_x_m - cam_x, odo);
    if (tm.marks.crosswalk) behaviour_.on_crosswalk_marks(capture_stamp_s, tm.marks.crosswalk_x_m - cam_x, odo);
  }
  // the camera's obstacle cue: a coloured upright object in the lane corridor ahead
  tm.obstacle = LaneObstacle{};
  if (config_.behaviour.enabled && config_.behaviour.camera_obstacle.enabled) {
    tm.obstacle = obstacle_.detect(frame_bgr, est);
    const double cam_x = config_.lanes.preprocess.camera.mount.x_m;
    behaviour_.on_camera_obstacle(capture_stamp_s, tm.obstacle.found, tm.obstacle.x_m - cam_x, odometry_at(capture_stamp_s));
  }
}

double Pipeline::odometry_at(Seconds stamp) const {
  double d = 0.0, h = 0.0;
  if (stamp < odometry_stamp_ && fusion_.odometry_between(stamp, odometry_stamp_, &d, &h)) return odometry_m_ - d;
  return odometry_m_;
}

void Pipeline::on_stop_line(Seconds capture_stamp_s, double distance_from_camera_m) {
  if (config_.behaviour.enabled) behaviour_.on_stop_line(capture_stamp_s, distance_from_camera_m, odometry_at(capture_stamp_s));
}

void Pipeline::on_imu(const ImuSample& s) {
  fusion_.on_imu(s);
  parking_.on_imu(s);
}

void Pipeline::on_encoder(const EncoderSample& s) {
  fusion_.on_encoder(s);
  parking_.on_encoder(s);
  if (std::isfinite(s.speed_mps)) encoder_speed_ = s.speed_mps;
  if (std::isfinite(s.distance_m) && s.stamp_s >= odometry_stamp_) {
    odometry_m_ = s.distance_m;
    odometry_stamp_ = s.stamp_s;
  }
}

void Pipeline::on_range(const RangeSample& s) {
  if (s.sensor < 0 || s.sensor > 255) return;
  if (ranges_.size() <= static_cast<std::size_t>(s.sensor)) ranges_.resize(static_cast<std::size_t>(s.sensor) + 1);
  ranges_[static_cast<std::size_t>(s.sensor)] = s;
  parking_.on_range(s);
}

double Pipeline::behaviour_speed(Seconds t) {
  Telemetry& tm = telemetry_;
  BehaviourInput in;
  in.t_s = t;
  // the odometry now: the latest encoder reading carried forward at the measured speed
  in.odometry_m = odometry_m_ + encoder_speed_ * std::clamp(t - odometry_stamp_, 0.0, 0.1);
  in.speed_mps = encoder_speed_;
  in.cruise_speed_mps = config_.cruise_speed_mps;
  const auto fs = static_cast<std::size_t>(config_.behaviour.front_sensor);
  if (fs < ranges_.size() && ranges_[fs].valid && t - ranges_[fs].stamp_s <= config_.behaviour.range_timeout_s) {
    in.front_range_valid = true;
    in.front_range_m = ranges_[fs].range_m;
  }
  in.parking_available = config_.parking.enabled;
  in.parking_active = parking_.active() || parking_request_;
  const BehaviourOutput& out = behaviour_.step(in);
  // the hand-over: the sequence takes the sign's distance from the camera
  if (out.request_parking && !parking_.active())
    request_parking(out.parking_sign_distance_m + config_.behaviour.front_from_camera_m, t);
  tm.behaviour = out.state;
  tm.highway = out.highway;
  for (const auto& e : out.events) emit(e);
  tm.odometry_m = in.odometry_m;
  return out.speed_mps;
}

void Pipeline::emit(StackEvent event) { pending_events_.push_back(std::move(event)); }

Command Pipeline::step(Seconds t) {
  Telemetry& tm = telemetry_;
  const DriveState state_before = tm.state;
  const double dt = stepped_ ? t - last_step_t_ : controller_.period_s();
  last_step_t_ = t;
  stepped_ = true;
  tm.stamp_s = t;
  tm.lane_lost_for_s = ever_valid_ ? std::max(0.0, t - last_valid_lane_t_) : t;

  // feedback: fused (propagated with IMU and encoder) or the held vision values
  double e = tm.vision_distance_m, theta = tm.vision_angle_rad;
  bool valid = ever_valid_ && tm.lane_lost_for_s <= config_.failsafe.lost_timeout_s;
  if (config_.feedback == FeedbackSource::Fused) {
    const HeadingEstimate h = fusion_.estimate(t);
    const LateralEstimate l = fusion_.lateral_estimate(t);
    if (h.valid && l.valid) {
      theta = h.theta_rad;
      e = l.offset_m;
    } else {
      valid = false;
    }
  }
  tm.distance_m = e;
  tm.heading_rad = theta;
  tm.feedback_valid = valid;

  // parking: the sign's hand-over, then the sequence's tick (its command replaces the lane
  // controller's while it steers; in its search and approach it sets the speed only)
  if (parking_request_) {
    parking_request_ = false;
    const double cam_x = config_.lanes.preprocess.camera.mount.x_m;
    parking_.request_parking(parking_request_distance_m_ + cam_x, parking_request_stamp_);
  }
  const bool parking = parking_.step(t, LaneContext{.valid = valid, .theta_rad = theta, .offset_m = e});
  const bool parking_steers = parking && parking_.steers();
  tm.parking_phase = parking_.phase();
  tm.parking_owns_command = parking;
  for (auto& ev : parking_.take_events()) emit(std::move(ev));
  if (parking_owned_ && !parking) {
    // lane keeping takes over again: a fresh integral, and the lane gets its timeout anew
    controller_.reset();
    last_valid_lane_t_ = t;
    tm.lane_lost_for_s = 0.0;
    valid = ever_valid_;
  }
  parking_owned_ = parking;

  // behaviour
  if (parking_steers) {
    // the manoeuvre does without the lane: no failsafe while it runs
    if (tm.state != DriveState::Stopped) tm.state = DriveState::Drive;
  } else switch (tm.state) {
    case DriveState::Waiting:
      if (valid) tm.state = DriveState::Drive;
      break;
    case DriveState::Drive:
      if (!valid) tm.state = DriveState::Failsafe;
      break;
    case DriveState::Failsafe:
      if (valid) tm.state = DriveState::Drive;
      break;
    case DriveState::Stopped:
      break;
  }

  Command cmd;
  const double step_dt = std::clamp(dt, 0.0, 1.0);
  switch (tm.state) {
    case DriveState::Waiting:
      wanted_speed_ = 0.0;
      cmd = {0.0, 0.0};
      break;
    case DriveState::Drive:
      if (parking_steers) {
        cmd = parking_.command();
        wanted_speed_ = std::abs(cmd.speed_mps);
        break;
      }
      wanted_speed_ = config_.behaviour.enabled ? behaviour_speed(t) : config_.cruise_speed_mps;
      cmd.steer_rad = controller_.step(step_dt, e, theta, encoder_speed_);
      cmd.speed_mps = parking ? parking_.command().speed_mps : wanted_speed_;
      break;
    case DriveState::Failsafe:
      wanted_speed_ = std::max(0.0, wanted_speed_ - config_.failsafe.decel_mps2 * step_dt);
      cmd.steer_rad = tm.command.steer_rad;  // held: no integration on stale feedback
      cmd.speed_mps = wanted_speed_;
      if (wanted_speed_ <= 0.0) tm.state = DriveState::Stopped;
      break;
    case DriveState::Stopped:
      wanted_speed_ = 0.0;
      cmd = {tm.command.steer_rad, 0.0};
      break;
  }
  tm.terms = controller_.terms();
  tm.command = cmd;
  if (tm.state != state_before) {
    emit({.stamp_s = t, .source = "pipeline", .what = std::string("state:") + to_string(tm.state),
          .cause = tm.state == DriveState::Drive       ? "valid lane feedback"
                   : tm.state == DriveState::Failsafe ? "lane feedback lost"
                                                       : "failsafe stopped the car"});
  }
  tm.events = std::move(pending_events_);
  pending_events_.clear();
  return cmd;
}

}  // namespace auriga::stack
