// Inputs and outputs of the robot's stack. Plain data, SI units, no dependencies
// beyond the standard library: the robot's ROS nodes fill these from their messages.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace auriga::stack {

/// Time on the robot's clock, seconds. The stack never reads a clock of its own.
using Seconds = double;

/// One IMU/compass reading (CMPS14-like).
struct ImuSample {
  Seconds stamp_s = 0.0;       // when the reading was taken
  double heading_rad = 0.0;    // compass heading, REP-103 (from +x, counter-clockwise)
  double yaw_rate_radps = 0.0; // positive counter-clockwise
};

/// One wheel-encoder reading.
struct EncoderSample {
  Seconds stamp_s = 0.0;
  double distance_m = 0.0;     // travelled since start (signed, quantized by ticks)
  double speed_mps = 0.0;      // signed
};

/// One time-of-flight range reading (VL53L1X-like).
struct RangeSample {
  Seconds stamp_s = 0.0;
  int sensor = 0;              // index of the sensor in the robot's configuration
  double range_m = 0.0;        // measured range; meaningful only when `valid`
  bool valid = false;          // false: nothing within range (out-of-range value)
};

/// What the stack asks of the actuators.
struct Command {
  double steer_rad = 0.0;      // front-wheel steering angle, positive turns left
  double speed_mps = 0.0;      // wanted forward speed
};

/// A decision or a phase change of one of the stack's modules ("behaviour", "parking", ...),
/// with its cause, for the robot's log and the simulator's record (events.csv).
struct StackEvent {
  Seconds stamp_s = 0.0;       // when it happened, on the robot's clock
  std::string source;          // the module: "behaviour", "parking", "pipeline"
  std::string what;            // what happened: a short identifier ("stop", "phase:reverse_right")
  std::string cause;           // why, in words a log reader understands ("stop sign at 0.42 m")
  bool operator==(const StackEvent&) const = default;
};

/// Where modules append their events; the pipeline hands them out once per control tick.
using EventLog = std::vector<StackEvent>;

}  // namespace auriga::stack
