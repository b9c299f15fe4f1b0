// The robot-facing facade of the stack: what a ROS node (or the simulator) feeds, and what it
// gets back. It keeps the robot's split: vision runs per camera frame (the Jetson), the IMU /
// encoder fusion and the lateral controller at the control rate (the ESP32).
//
//   on_camera(stamp, frame)   lane pipeline -> vision distance / angle / curvature -> fusion
//   on_imu / on_encoder       fusion history (heading and distance travelled)
//   on_range                  latest range per sensor (parking, later)
//   on_camera (signs)         every 1 / signs.rate_hz: SignDetector -> distance -> SignObservation
//   step(t)                   fused errors -> LateralController -> Command; failsafe
//
// No clock, no file I/O, no exceptions in the per-frame path: every input carries its stamp,
// every output its validity.
//
// Failsafe: when no valid lane estimate has arrived for longer than `lost_timeout_s`, the
// pipeline enters Failsafe: it keeps the last steering (held, not integrated), and ramps the
// speed command down at `decel_mps2`. A valid lane before the car stops returns it to Drive;
// once the wanted speed reaches zero it is Stopped, and stays so until reset().
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "auriga/stack/behaviour.hpp"
#include "auriga/stack/control.hpp"
#include "auriga/stack/heading_fusion.hpp"
#include "auriga/stack/lane.hpp"
#include "auriga/stack/parking.hpp"
#include "auriga/stack/signs.hpp"
#include "auriga/stack/types.hpp"

namespace auriga::stack {

/// Lane-loss failsafe.
struct FailsafeConfig {
  double lost_timeout_s = 0.5;   // s, lane lost this long -> slow down
  double decel_mps2 = 1.0;       // m/s^2, how fast the wanted speed ramps to zero
};
void validate(const FailsafeConfig& c);
template <class Ar>
void fields(Ar& ar, FailsafeConfig& c) {
  ar("lost_timeout_s", c.lost_timeout_s, "s", 0.01, 60.0, "lane lost this long -> failsafe");
  ar("decel_mps2", c.decel_mps2, "m/s^2", 0.01, 20.0, "deceleration of the wanted speed in failsafe");
}

/// Which estimate feeds the controller.
enum class FeedbackSource {
  Fused,   // vision re-anchored and propagated with IMU + encoder at the control rate
  Vision   // the latest vision values, held between frames (zero-order hold)
};

/// Everything the stack needs.
struct PipelineConfig {
  LanePipelineConfig lanes;           // perception
  ControllerConfig controller;        // lateral control
  HeadingFusionConfig fusion;         // multi-rate heading (and distance) fusion
  FailsafeConfig failsafe;
  SignsConfig signs;                  // traffic-sign detection (off by default)
  BehaviourConfig behaviour;          // decisions over signs, lights, crosswalks, obstacles (off by default)
  ParkingConfig parking;              // parking on the parking sign (off by default)
  FeedbackSource feedback = FeedbackSource::Fused;
  double cruise_speed_mps = 0.5;      // m/s, wanted speed while driving
  /// Vehicle-frame x (m) where the distance and angle errors are taken from the fitted path.
  /// < 0: the bottom row of the bird's-eye image (the paper's "bottommost point"). The
  /// simulator sets it to the camera's ground point, where its ground truth is measured.
  double measure_at_x_m = -1.0;
};
void validate(const PipelineConfig& c);
template <class Ar>
void fields(Ar& ar, PipelineConfig& c) {
  ar("lanes", c.lanes, "lane perception: preprocessing, tracker, fitting");
  ar("controller", c.controller, "lateral controller (paper section 2.2)");
  ar("fusion", c.fusion, "multi-rate heading fusion");
  ar("failsafe", c.failsafe, "lane-loss failsafe");
  ar("signs", c.signs, "traffic-sign detection (paper section 3.3)");
  ar("behaviour", c.behaviour, "behaviour layer: stop signs, lights, crosswalks, obstacles, highway, parking");
  ar("parking", c.parking, "parking sequence on the parking sign (paper section 3.3.2)");
  ar.choice("feedback", c.feedback, {{"fused", FeedbackSource::Fused}, {"vision", FeedbackSource::Vision}},
            "controller feedback: fused with IMU/encoder, or vision alone (held between frames)");
  ar("cruise_speed_mps", c.cruise_speed_mps, "m/s", 0.0, 10.0, "wanted speed while driving");
  ar("measure_at_x_m", c.measure_at_x_m, "m", -1.0, 10.0,
     "vehicle-frame x where e and theta are read off the fitted path (< 0: bottom row)");
}

/// The behaviour state.
enum class DriveState { Waiting, Drive, Failsafe, Stopped };
const char* to_string(DriveState s);

/// What the stack believed and did at its last step, for logging and the simulator's record.
struct Telemetry {
  Seconds stamp_s = 0.0;               // time of the last step()
  DriveState state = DriveState::Waiting;
  // latest vision result
  Seconds vision_stamp_s = -1.0;       // capture stamp of the latest processed frame
  LaneQuality lane_quality = LaneQuality::NoLane;
  bool lane_valid = false;
  double vision_distance_m = 0.0;      // car left of the midline, m (LaneEstimate sign)
  double vision_angle_rad = 0.0;       // car rotated left of the road, rad
  double vision_curvature_1pm = 0.0;   // road curvature ahead, from the fitted path
  // what the controller used
  double distance_m = 0.0;
  double heading_rad = 0.0;
  bool feedback_valid = false;
  ControllerTerms terms;
  Command command;
  double lane_lost_for_s = 0.0;        // time since the last valid lane estimate
  std::uint64_t frames = 0;            // frames processed
  std::uint64_t frames_valid = 0;      // frames with a valid lane estimate
  // signs
  std::uint64_t sign_frames = 0;       // frames the sign detector ran on
  Seconds signs_stamp_s = -1.0;        // capture stamp of the last frame it ran on
  std::vector<SignObservation> signs;  // what it saw there (class ids of the SignClass table)
  // lane identity (lanes.identity) and the fusion's mix-up rule
  int lane_relabelled = 0;             // latest frame: markings whose label the prediction changed
  std::uint64_t frames_relabelled = 0; // frames where it changed any
  bool vision_mixup = false;           // latest frame left out by the fusion as a lane mix-up
  std::uint64_t frames_mixup = 0;      // frames left out so
  // behaviour (behaviour.enabled)
  BehaviourState behaviour = BehaviourState::Cruise;
  bool highway = false;                // between a highway entrance and exit sign
  double odometry_m = 0.0;             // encoder distance at the last step()
  RoadMarks marks;                     // the latest frame's stop line / zebra (behaviour.marks.enabled)
  LaneObstacle obstacle;               // the latest frame's camera obstacle cue (behaviour.camera_obstacle.enabled)
  // the modules' decisions and phase changes since the previous step() (handed out by step())
  EventLog events;
  // parking
  ParkingPhase parking_phase = ParkingPhase::Idle;
  bool parking_owns_command = false;   // the parking sequence's command replaced the lane controller's
};

/// The robot's stack behind one facade.
class Pipeline {
 public:
  explicit Pipeline(const PipelineConfig& config);

  /// A camera frame (BGR8, the camera's native size) captured at `capture_stamp_s`: the lane
  /// pipeline, then the sign detector when it is due. The two halves are public too, so that a
  /// caller can time them apart or run them on two threads.
  void on_camera(Seconds capture_stamp_s, const cv::Mat& frame_bgr);
  void on_camera_lanes(Seconds capture_stamp_s, const cv::Mat& frame_bgr);
  /// Runs the detector if signs are enabled and 1 / rate_hz has passed since its last run;
  /// returns whether it ran.
  bool on_camera_signs(Seconds capture_stamp_s, const cv::Mat& frame_bgr);
  void on_imu(const ImuSample& s);
  void on_encoder(const EncoderSample& s);
  void on_range(const RangeSample& s);

  /// Starts the parking sequence (the parking sign `sign_distance_m` ahead of the camera at
  /// `stamp_s`); the pipeline calls it itself when the detector reports the parking sign within
  /// parking.trigger_distance_m. Takes effect at the next step().
  void request_parking(double sign_distance_m, Seconds stamp_s);
  const ParkingSequence& parking() const { return parking_; }

  /// One control tick at time t: returns the command for the actuators.
  Command step(Seconds t);

  /// Back to Waiting, integral and fusion cleared.
  void reset();

  /// Records an event of one of the stack's modules; the next step() publishes it in
  /// `telemetry().events` (the events of one control period, in the order they happened).
  void emit(StackEvent event);

  const Telemetry& telemetry() const { return telemetry_; }
  const LaneResult& lane_result() const { return lanes_.result(); }
  const LanePipeline& lanes() const { return lanes_; }
  /// The road's lane geometry changed where the car is (a highway section): the lane pipeline
  /// and the fusion's mix-up width follow it from the next frame on. Throws
  /// std::invalid_argument on a geometry the lane config would reject.
  void set_lane_geometry(const LaneGeometry& geometry);
  const PipelineConfig& config() const { return config_; }
  /// The sign detector (null when signs are off).
  const SignDetector* sign_detector() const { return signs_.get(); }
  /// The behaviour layer (its state is also in telemetry()).
  const Behaviour& behaviour() const { return behaviour_; }
  /// A stop line seen in the bird's-eye view of the frame captured at `capture_stamp_s`,
  /// `distance_from_camera_m` ahead of the camera (for the behaviour's stop). With
  /// behaviour.enabled and behaviour.marks.enabled, on_camera_lanes() finds the stop lines and
  /// zebra crosswalks itself (RoadMarksDetector on the lane pipeline's binary bird's-eye image)
  /// and calls this and the behaviour's on_crosswalk_marks.
  void on_stop_line(Seconds capture_stamp_s, double distance_from_camera_m);
  /// Latest reading of each range sensor (index = RangeSample::sensor).
  const std::vector<RangeSample>& ranges() const { return ranges_; }

 private:
  PipelineConfig config_;
  LanePipeline lanes_;
  HeadingFusion fusion_;
  LateralController controller_;
  Telemetry telemetry_;
  EventLog pending_events_;             // emitted since the last step()
  std::vector<RangeSample> ranges_;
  std::unique_ptr<SignDetector> signs_;
  Behaviour behaviour_;
  RoadMarksDetector marks_;
  LaneObstacleDetector obstacle_;      // on the lane pipeline's camera model (after lanes_)
  double odometry_m_ = 0.0;            // latest encoder distance
  Seconds odometry_stamp_ = 0.0;
  /// Encoder distance at a past stamp (the latest, less what the fusion's history says was
  /// travelled since).
  double odometry_at(Seconds stamp) const;
  /// The behaviour's wanted speed at a control tick in Drive.
  double behaviour_speed(Seconds t);
  ParkingSequence parking_;
  bool parking_request_ = false;
  double parking_request_distance_m_ = 0.0;
  Seconds parking_request_stamp_ = 0.0;
  bool parking_owned_ = false;         // the sequence owned the command at the last step
  bool have_distance_ = false;
  SignDistanceModel distance_;
  std::vector<int> sign_class_of_model_;   // model class index -> SignClass id (-1: not in the table)
  Seconds last_signs_stamp_ = -1e300;
  double last_step_t_ = 0.0;
  bool stepped_ = false;
  Seconds last_valid_lane_t_ = 0.0;
  bool ever_valid_ = false;
  double wanted_speed_ = 0.0;
  double encoder_speed_ = 0.0;
  Seconds last_frame_stamp_ = 0.0;
  bool have_frame_ = false;
};

}  // namespace auriga::stack
