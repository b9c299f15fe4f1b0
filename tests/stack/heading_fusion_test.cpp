// Tests of stack/src/heading_fusion.cpp: multi-rate fusion of the late vision angle with the IMU
// heading and the encoder distance (paper section 2.2, Fig. 5), alone and in a closed loop with
// the lateral controller on a kinematic bicycle (inside this file, no sim/).
#include "auriga/stack/heading_fusion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "auriga/stack/control.hpp"

namespace auriga::stack {
namespace {

constexpr double kPi = std::numbers::pi;

double wrap_pi(double a) { return std::remainder(a, 2.0 * kPi); }

// ---------------------------------------------------------------- unit behaviour

// feeds IMU and encoder at 100 Hz for a car with heading psi(t) and distance s(t)
template <class Psi, class S>
void feed(HeadingFusion& f, double t0, double t1, Psi psi, S s, double dt = 0.01) {
  for (int k = 0;; ++k) {
    const double t = t0 + k * dt;
    if (t > t1 + 1e-12) break;
    const double h = 1e-6;
    f.on_imu({t, wrap_pi(psi(t)), (psi(t + h) - psi(t - h)) / (2 * h)});
    f.on_encoder({t, s(t), (s(t + h) - s(t - h)) / (2 * h)});
  }
}

TEST(HeadingFusion, LateFrameIsReanchoredAtItsCaptureTime) {
  // the measuring point is the encoder's point (lever arm 0) in these unit tests, unless said
  // straight road, car turning at 0.4 rad/s: a frame captured at 0.5 s and delivered at 0.6 s
  // must give the heading error of 0.6 s, not the one seen 100 ms ago
  HeadingFusion f(HeadingFusionConfig{.vision_gain = 1.0, .lever_arm_m = 0.0});
  auto psi = [](double t) { return 0.1 + 0.4 * t; };
  auto s = [](double t) { return 0.5 * t; };
  const double theta0 = 0.02;  // heading error at t = 0 (road heading = 0.08)
  auto theta_true = [&](double t) { return theta0 + 0.4 * t; };
  feed(f, 0.0, 0.6, psi, s);
  ASSERT_TRUE(f.on_vision(0.5, theta_true(0.5), 0.0, true));
  const HeadingEstimate e = f.estimate(0.6);
  EXPECT_TRUE(e.valid);
  EXPECT_TRUE(e.propagated);
  EXPECT_NEAR(e.age_s, 0.1, 1e-12);
  EXPECT_NEAR(e.theta_rad, theta_true(0.6), 1e-9);
  // between samples and slightly past the newest: interpolated, then rate-extrapolated
  EXPECT_NEAR(f.estimate(0.55).theta_rad, theta_true(0.55), 1e-9);
  EXPECT_NEAR(f.estimate(0.63).theta_rad, theta_true(0.63), 1e-6);
}

TEST(HeadingFusion, RoadCurvatureOverTheDistanceIsRemoved) {
  // following an arc of curvature 1.25 /m exactly: the IMU heading grows at v kappa while the
  // heading error stays zero; only the kappa * distance correction keeps the estimate at 0
  auto psi = [](double t) { return 1.25 * 0.5 * t; };
  auto s = [](double t) { return 0.5 * t; };
  HeadingFusion with(HeadingFusionConfig{.vision_gain = 1.0, .lever_arm_m = 0.0});
  feed(with, 0.0, 1.0, psi, s);
  ASSERT_TRUE(with.on_vision(0.6, 0.0, 1.25, true));
  EXPECT_NEAR(with.estimate(1.0).theta_rad, 0.0, 1e-9);
  HeadingFusion without(HeadingFusionConfig{.vision_gain = 1.0, .lever_arm_m = 0.0});
  feed(without, 0.0, 1.0, psi, s);
  ASSERT_TRUE(without.on_vision(0.6, 0.0, 0.0, true));
  EXPECT_NEAR(without.estimate(1.0).theta_rad, 1.25 * 0.5 * 0.4, 1e-9);
}

TEST(HeadingFusion, CompassWrapDoesNotJump) {
  // heading through +-pi: the history unwraps it
  auto psi = [](double t) { return kPi - 0.05 + 0.5 * t; };
  auto s = [](double t) { return 0.5 * t; };
  HeadingFusion f(HeadingFusionConfig{.vision_gain = 1.0, .lever_arm_m = 0.0});
  feed(f, 0.0, 0.4, psi, s);
  ASSERT_TRUE(f.on_vision(0.0, 0.0, 0.0, true));
  EXPECT_NEAR(f.estimate(0.4).theta_rad, 0.2, 1e-9);
}

TEST(HeadingFusion, ComplementaryGainAveragesFrames) {
  // still car: the first frame anchors, later ones move the anchor by vision_gain
  HeadingFusion f(HeadingFusionConfig{.vision_gain = 0.5, .lever_arm_m = 0.0});
  feed(f, 0.0, 1.0, [](double) { return 0.3; }, [](double) { return 0.0; });
  ASSERT_TRUE(f.on_vision(0.1, 0.10, 0.0, true));
  EXPECT_NEAR(f.estimate(0.2).theta_rad, 0.10, 1e-12);
  ASSERT_TRUE(f.on_vision(0.2, 0.20, 0.0, true));
  EXPECT_NEAR(f.estimate(0.3).theta_rad, 0.15, 1e-12);
  ASSERT_TRUE(f.on_vision(0.3, 0.05, 0.0, true));
  EXPECT_NEAR(f.estimate(0.3).theta_rad, 0.10, 1e-12);
  EXPECT_EQ(f.stats().frames_used, 3u);
}

// With a time constant, a frame's weight follows the time since the previous one: the same
// blend per second at any camera rate (a slow camera gets a larger gain per frame).
TEST(HeadingFusion, GainTimeConstantWeighsByTheTimeBetweenFrames) {
  const double tau = 0.28;
  HeadingFusion f(HeadingFusionConfig{.vision_gain = 0.3, .gain_time_constant_s = tau, .lever_arm_m = 0.0});
  feed(f, 0.0, 1.0, [](double) { return 0.3; }, [](double) { return 0.0; });
  ASSERT_TRUE(f.on_vision(0.1, 0.10, 0.0, true));  // the first frame anchors
  EXPECT_NEAR(f.estimate(0.1).theta_rad, 0.10, 1e-12);
  ASSERT_TRUE(f.on_vision(0.133, 0.20, 0.0, true));  // 30 Hz spacing
  const double g30 = 1.0 - std::exp(-0.033 / tau);
  EXPECT_NEAR(f.estimate(0.133).theta_rad, 0.10 + g30 * 0.10, 1e-9);
  const double before = f.estimate(0.383).theta_rad;
  ASSERT_TRUE(f.on_vision(0.383, 0.0, 0.0, true));  // 4 Hz spacing
  const double g4 = 1.0 - std::exp(-0.25 / tau);
  EXPECT_NEAR(f.estimate(0.383).theta_rad, before + g4 * (0.0 - before), 1e-9);
  EXPECT_GT(g4, 0.55);
  EXPECT_LT(g30, 0.12);
  HeadingFusionConfig bad;
  bad.gain_time_constant_s = -1;
  EXPECT_THROW(validate(bad), std::invalid_argument);
}

TEST(HeadingFusion, DriftEstimateConvergesToTheGyroBias) {
  // still car, true heading error 0, IMU heading creeping at 0.02 rad/s: the alpha-beta
  // drift estimate learns the creep and the propagated estimate stops drifting between frames
  HeadingFusion f(HeadingFusionConfig{.vision_gain = 0.3, .drift_gain = 0.3 * 0.3 / 1.7});
  auto psi = [](double t) { return 0.4 + 0.02 * t; };
  auto s = [](double) { return 0.0; };
  for (int frame = 0; frame < 300; ++frame) {  // 30 s of 10 Hz frames
    const double t = 0.1 * frame;
    feed(f, t, t + 0.09, psi, s);
    f.on_vision(t, 0.0, 0.0, true);
  }
  const HeadingEstimate e = f.estimate(29.99);
  EXPECT_NEAR(e.drift_radps, 0.02, 1e-3);
  EXPECT_NEAR(e.theta_rad, 0.0, 2e-4);
  // without the drift estimate the error grows by 2 mrad per frame and settles at
  // (1 - g) / g times that, plus the 90 ms since the last frame
  HeadingFusion g(HeadingFusionConfig{.vision_gain = 0.3});
  for (int frame = 0; frame < 300; ++frame) {
    const double t = 0.1 * frame;
    feed(g, t, t + 0.09, psi, s);
    g.on_vision(t, 0.0, 0.0, true);
  }
  EXPECT_NEAR(g.estimate(29.99).theta_rad, 0.002 * 0.7 / 0.3 + 0.02 * 0.09, 2e-4);
}

TEST(HeadingFusion, StaleOldOrInvalidFramesAreHandled) {
  HeadingFusion f(HeadingFusionConfig{.max_age_s = 0.3, .history_size = 50});
  feed(f, 0.0, 1.0, [](double t) { return 0.2 * t; }, [](double t) { return 0.5 * t; });
  EXPECT_FALSE(f.estimate(1.0).valid);                 // nothing yet
  EXPECT_FALSE(f.on_vision(0.9, 0.0, 0.0, false));      // lane lost
  EXPECT_FALSE(f.on_vision(0.3, 0.0, 0.0, true));       // older than the 0.5 s of history
  EXPECT_FALSE(f.on_vision(0.9, std::nan(""), 0.0, true));
  EXPECT_TRUE(f.on_vision(0.8, 0.01, 0.0, true));
  EXPECT_FALSE(f.on_vision(0.7, 0.01, 0.0, true));      // out of order
  EXPECT_EQ(f.stats().frames_rejected, 4u);
  EXPECT_TRUE(f.estimate(1.0).valid);
  EXPECT_TRUE(f.estimate(1.05).valid);
  const HeadingEstimate stale = f.estimate(1.2);
  EXPECT_FALSE(stale.valid);
  EXPECT_NEAR(stale.age_s, 0.4, 1e-12);
  // samples out of order or non-finite are counted and ignored
  f.on_imu({0.5, 0.0, 0.0});
  f.on_encoder({1.1, std::nan(""), 0.0});
  EXPECT_EQ(f.stats().samples_rejected, 2u);
  f.reset();
  EXPECT_FALSE(f.estimate(1.0).valid);
}

TEST(HeadingFusion, WithoutImuTheVisionValueIsHeld) {
  HeadingFusion f(HeadingFusionConfig{.vision_gain = 1.0, .use_imu = false});
  feed(f, 0.0, 1.0, [](double t) { return 0.5 * t; }, [](double t) { return 0.5 * t; });
  ASSERT_TRUE(f.on_vision(0.5, 0.07, 0.0, true, 0.02));
  const HeadingEstimate h = f.estimate(0.7);
  EXPECT_DOUBLE_EQ(h.theta_rad, 0.07);
  EXPECT_FALSE(h.propagated);
  const LateralEstimate l = f.lateral_estimate(0.7);
  EXPECT_DOUBLE_EQ(l.offset_m, 0.02);
  EXPECT_TRUE(l.valid);
}

TEST(HeadingFusion, LateralOffsetPropagatesWithSinThetaOverDistance) {
  // straight road, heading error 0.1 rad held, 0.5 m/s: e grows by 0.5 * sin(0.1) per second
  HeadingFusionConfig cfg{.vision_gain = 1.0, .lateral_gain = 1.0, .lever_arm_m = 0.0};
  HeadingFusion f(cfg);
  feed(f, 0.0, 1.0, [](double) { return 0.1; }, [](double t) { return 0.5 * t; });
  EXPECT_FALSE(f.lateral_estimate(1.0).valid);  // no distance error received yet
  ASSERT_TRUE(f.on_vision(0.6, 0.1, 0.0, true, 0.01));
  const LateralEstimate l = f.lateral_estimate(1.0);
  EXPECT_TRUE(l.valid);
  EXPECT_TRUE(l.propagated);
  EXPECT_NEAR(l.offset_m, 0.01 + 0.5 * 0.4 * std::sin(0.1), 1e-9);
  // the lever arm adds d * (sin theta(t) - sin theta(t_c)): zero here, theta is constant
  HeadingFusion g(HeadingFusionConfig{.vision_gain = 1.0, .lateral_gain = 1.0, .lever_arm_m = 0.3});
  feed(g, 0.0, 1.0, [](double t) { return 0.2 * t; }, [](double) { return 0.0; });
  ASSERT_TRUE(g.on_vision(0.5, 0.0, 0.0, true, 0.0));
  EXPECT_NEAR(g.lateral_estimate(1.0).offset_m, 0.3 * std::sin(0.1), 1e-7);
}

// A distance error a lane away from the propagated estimate (the pipeline took the neighbouring
// lane) is left out while the anchor is young; after gate_max_s the next frame is taken
// (re-acquisition), and without the gate every frame is.
TEST(HeadingFusion, InnovationGateLeavesOutLaneJumpsThenReacquires) {
  HeadingFusionConfig cfg{.vision_gain = 1.0, .lateral_gain = 1.0, .lever_arm_m = 0.0};
  cfg.innovation_gate_m = 0.1;
  cfg.gate_max_s = 0.3;
  HeadingFusion f(cfg);
  feed(f, 0.0, 2.0, [](double) { return 0.0; }, [](double t) { return 0.5 * t; });
  ASSERT_TRUE(f.on_vision(0.10, 0.0, 0.0, true, 0.01));
  ASSERT_TRUE(f.on_vision(0.13, 0.0, 0.0, true, 0.03));  // 2 cm: inside the gate
  EXPECT_FALSE(f.on_vision(0.17, 0.0, 0.0, true, 0.03 - 0.37));
  EXPECT_FALSE(f.on_vision(0.40, 0.0, 0.0, true, 0.03 - 0.37));
  EXPECT_NEAR(f.lateral_estimate(0.40).offset_m, 0.03, 1e-9);
  EXPECT_EQ(f.stats().frames_gated, 2u);
  // 0.3 s after the last frame taken: the jump is accepted
  ASSERT_TRUE(f.on_vision(0.44, 0.0, 0.0, true, 0.03 - 0.37));
  EXPECT_NEAR(f.lateral_estimate(0.44).offset_m, 0.03 - 0.37, 1e-9);
  // no gate: taken at once
  cfg.innovation_gate_m = 0.0;
  HeadingFusion g(cfg);
  feed(g, 0.0, 1.0, [](double) { return 0.0; }, [](double t) { return 0.5 * t; });
  ASSERT_TRUE(g.on_vision(0.10, 0.0, 0.0, true, 0.01));
  EXPECT_TRUE(g.on_vision(0.13, 0.0, 0.0, true, 0.01 - 0.37));
  EXPECT_EQ(g.stats().frames_gated, 0u);
}

// A vision angle far from the propagated heading error (a fit bent the wrong way: the IMU
// carries the heading between frames) is left out like a distance outlier, then re-acquired
// after gate_max_s; without the angle gate it is taken at once.
TEST(HeadingFusion, AngleGateLeavesOutAWrongWayAngleThenReacquires) {
  HeadingFusionConfig cfg{.vision_gain = 1.0, .lateral_gain = 1.0, .lever_arm_m = 0.0};
  cfg.angle_gate_rad = 0.3;
  cfg.gate_max_s = 0.3;
  HeadingFusion f(cfg);
  feed(f, 0.0, 2.0, [](double) { return 0.0; }, [](double t) { return 0.5 * t; });
  ASSERT_TRUE(f.on_vision(0.10, -0.25, 0.0, true, 0.0));
  ASSERT_TRUE(f.on_vision(0.13, -0.05, 0.0, true, 0.0));  // 0.2 rad: inside the gate
  EXPECT_FALSE(f.on_vision(0.17, 0.30, 0.0, true, 0.0));  // 0.35 rad the wrong way
  EXPECT_FALSE(f.on_vision(0.40, 0.30, 0.0, true, 0.0));
  EXPECT_NEAR(f.estimate(0.40).theta_rad, -0.05, 1e-9);
  EXPECT_EQ(f.stats().frames_gated, 2u);
  ASSERT_TRUE(f.on_vision(0.44, 0.30, 0.0, true, 0.0));  // 0.31 s after the last frame taken
  EXPECT_NEAR(f.estimate(0.44).theta_rad, 0.30, 1e-9);
  cfg.angle_gate_rad = 0.0;
  HeadingFusion g(cfg);
  feed(g, 0.0, 1.0, [](double) { return 0.0; }, [](double t) { return 0.5 * t; });
  ASSERT_TRUE(g.on_vision(0.10, -0.25, 0.0, true, 0.0));
  EXPECT_TRUE(g.on_vision(0.13, 0.30, 0.0, true, 0.0));
  EXPECT_EQ(g.stats().frames_gated, 0u);
}

// A jump of about a lane width contradicts the propagated state: with mixup_max_s it is left
// out for longer than any other outlier (0.45 s against 0.3 s) and counted as a mix-up; an
// outlier of another size is re-acquired after gate_max_s as before.
TEST(HeadingFusion, ALaneWidthJumpIsHeldOutLongerAsAMixUp) {
  HeadingFusionConfig cfg{.vision_gain = 1.0, .lateral_gain = 1.0, .lever_arm_m = 0.0};
  cfg.innovation_gate_m = 0.1;
  cfg.gate_max_s = 0.3;
  cfg.mixup_max_s = 0.45;
  HeadingFusion f(cfg);
  f.set_lane_width(0.37);
  feed(f, 0.0, 2.0, [](double) { return 0.0; }, [](double t) { return 0.5 * t; });
  ASSERT_TRUE(f.on_vision(0.10, 0.0, 0.0, true, 0.01));
  EXPECT_FALSE(f.on_vision(0.20, 0.0, 0.0, true, 0.01 - 0.36));
  EXPECT_TRUE(f.last_was_mixup());
  EXPECT_FALSE(f.on_vision(0.45, 0.0, 0.0, true, 0.01 - 0.36));  // past gate_max_s: still out
  EXPECT_FALSE(f.on_vision(0.53, 0.0, 0.0, true, 0.01 - 0.38));
  EXPECT_EQ(f.stats().frames_mixup, 3u);
  EXPECT_NEAR(f.lateral_estimate(0.53).offset_m, 0.01, 1e-9);
  ASSERT_TRUE(f.on_vision(0.56, 0.0, 0.0, true, 0.01 - 0.37));  // 0.46 s: re-acquired
  EXPECT_FALSE(f.last_was_mixup());
  // a 20 cm outlier is no mix-up: taken again after gate_max_s
  HeadingFusion g(cfg);
  g.set_lane_width(0.37);
  feed(g, 0.0, 2.0, [](double) { return 0.0; }, [](double t) { return 0.5 * t; });
  ASSERT_TRUE(g.on_vision(0.10, 0.0, 0.0, true, 0.01));
  EXPECT_FALSE(g.on_vision(0.20, 0.0, 0.0, true, 0.21));
  EXPECT_FALSE(g.last_was_mixup());
  EXPECT_TRUE(g.on_vision(0.41, 0.0, 0.0, true, 0.21));
  EXPECT_EQ(g.stats().frames_mixup, 0u);
  // without a lane width the rule is off
  HeadingFusion h(cfg);
  feed(h, 0.0, 2.0, [](double) { return 0.0; }, [](double t) { return 0.5 * t; });
  ASSERT_TRUE(h.on_vision(0.10, 0.0, 0.0, true, 0.01));
  EXPECT_FALSE(h.on_vision(0.20, 0.0, 0.0, true, 0.01 - 0.37));
  EXPECT_TRUE(h.on_vision(0.41, 0.0, 0.0, true, 0.01 - 0.37));
}

TEST(HeadingFusion, EncoderGapsAreHandled) {
  // no encoder at all: the road's turn cannot be removed, the IMU change alone is used
  HeadingFusion imu_only(HeadingFusionConfig{.vision_gain = 1.0, .lever_arm_m = 0.0});
  for (int k = 0; k <= 50; ++k) imu_only.on_imu({0.01 * k, 0.3 * 0.01 * k, 0.3});
  ASSERT_TRUE(imu_only.on_vision(0.2, 0.0, 1.0, true));
  EXPECT_TRUE(imu_only.estimate(0.5).valid);
  EXPECT_NEAR(imu_only.estimate(0.5).theta_rad, 0.09, 1e-9);
  // an encoder history that does not reach back to the frame: not covered, so not valid
  HeadingFusion late(HeadingFusionConfig{.vision_gain = 1.0, .lever_arm_m = 0.0});
  for (int k = 0; k <= 50; ++k) late.on_imu({0.01 * k, 0.0, 0.0});
  for (int k = 40; k <= 50; ++k) late.on_encoder({0.01 * k, 0.005 * k, 0.5});
  ASSERT_TRUE(late.on_vision(0.2, 0.0, 1.0, true));
  EXPECT_FALSE(late.estimate(0.5).valid);
}

TEST(HeadingFusion, ValidateNamesTheFieldAndTheRule) {
  EXPECT_NO_THROW(validate(HeadingFusionConfig{}));
  try {
    validate(HeadingFusionConfig{.vision_gain = 0.0});
    FAIL() << "zero gain accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "fusion.vision_gain = 0: must be within [0.001, 1]");
  }
  EXPECT_THROW(validate(HeadingFusionConfig{.history_size = 2}), std::invalid_argument);
  EXPECT_THROW(validate(HeadingFusionConfig{.max_age_s = std::nan("")}), std::invalid_argument);
}

struct CountingArchive {
  int numbers = 0, flags = 0;
  bool defaults_in_range = true;
  template <class T>
  void operator()(const char*, T& v, const char*, double lo, double hi, const char*) {
    if constexpr (std::is_same_v<T, bool>) ++flags; else ++numbers;
    const double x = static_cast<double>(v);
    if (x < lo || x > hi) defaults_in_range = false;
  }
};

TEST(HeadingFusion, FieldListCoversEveryField) {
  HeadingFusionConfig c;
  CountingArchive ar;
  fields(ar, c);
  EXPECT_EQ(ar.numbers, 15);
  EXPECT_EQ(ar.flags, 1);
  EXPECT_TRUE(ar.defaults_in_range);
}

// ---------------------------------------------------------------- synthetic car

// deterministic normal deviates on any platform (Box-Muller on mt19937_64's raw output)
class Gauss {
 public:
  explicit Gauss(std::uint64_t seed) : rng_(seed) {}
  double operator()(double sigma) {
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937_64 rng_;
};

// a road of repeating constant-curvature pieces: straight, left arc, straight, right arc
struct Course {
  struct Piece { double length_m, kappa_1pm; };
  std::vector<Piece> pieces;
  double kappa_at(double s) const {
    double period = 0.0;
    for (const Piece& p : pieces) period += p.length_m;
    double r = std::fmod(s, period);
    for (const Piece& p : pieces) {
      if (r < p.length_m) return p.kappa_1pm;
      r -= p.length_m;
    }
    return pieces.back().kappa_1pm;
  }
};

Course arc_course() { return {{{100.0, 1.0 / 1.2}}}; }  // one long left arc, radius 1.2 m
Course s_course() { return {{{1.0, 0.0}, {1.6, 1.0}, {0.8, 0.0}, {1.6, -1.0}}}; }

// Frenet kinematic bicycle at the rear axle; world heading = road heading + theta
struct Car {
  double wheelbase_m = 0.26;
  double s = 0.0, e = 0.0, theta = 0.0, road_heading = 0.0, travelled = 0.0;
  void step(double dt, double v, double delta, const Course& road) {
    const double kappa = road.kappa_at(s);
    const double s_dot = v * std::cos(theta) / (1.0 - kappa * e);
    e += dt * v * std::sin(theta);
    theta += dt * (v / wheelbase_m * std::tan(delta) - kappa * s_dot);
    road_heading += dt * kappa * s_dot;
    s += dt * s_dot;
    travelled += dt * v;
  }
  double heading() const { return road_heading + theta; }
};

struct Sensors {
  int camera_period_ticks = 33;   // at the 1 kHz truth rate (30 Hz)
  int latency_ticks = 60;         // capture to delivery
  double sigma_theta_rad = 0.02;  // vision angle noise
  double sigma_e_m = 0.008;       // vision distance noise
  double sigma_kappa_1pm = 0.1;   // vision curvature noise
  double imu_bias_radps = 0.02;   // gyro bias: the IMU heading drifts by this
  double imu_offset_rad = 0.7;    // constant compass offset
  double imu_noise_rad = 0.002;
  double encoder_tick_m = 2.0 * kPi * 0.0325 / 40.0;  // 40 ticks per wheel turn
};

enum class Feedback { Truth, Fused, VisionHold };

struct LoopResult {
  double rms_theta_fused = 0.0, rms_theta_hold = 0.0;  // estimate errors vs truth, rad
  double rms_e_fused = 0.0, rms_e_hold = 0.0;          // m
  double rms_lateral = 0.0, max_lateral = 0.0;         // the car's true offset, m
  double steer_variation_rad = 0.0;                    // total variation of the command
};

// drives `seconds` at 0.5 m/s; the controller at 100 Hz is fed by `feedback`; IMU and
// encoder at 100 Hz; vision frames are captured every camera_period_ticks and delivered
// latency_ticks later. Both estimators run side by side whatever drives the car.
struct Loop {
  double speed_mps = 0.5;
  double lookahead_m = 0.0;     // vision measures e and theta this far ahead of the rear axle
  double dither_rad = 0.0;      // amplitude of a 0.4 Hz steering weave added to the command
  double e0_m = 0.0;            // initial offset
  ControllerConfig controller;
  HeadingFusionConfig fusion;
};

LoopResult simulate(const Course& road, const Sensors& sn, Feedback feedback, double seconds,
             std::uint64_t seed, const Loop& loop) {
  Gauss noise(seed);
  Car car;
  car.e = loop.e0_m;
  HeadingFusionConfig fcfg = loop.fusion;
  fcfg.lever_arm_m = loop.lookahead_m;
  HeadingFusion fusion(fcfg);
  LateralController control(loop.controller);
  const double v = loop.speed_mps, dt = 0.001, d = loop.lookahead_m;
  // the measured point P, d ahead along the car's axis, projected on the midline: its offset,
  // the heading error against the road there and the curvature there (what the lane fit sees)
  struct Measured { double e, theta, kappa; };
  auto measure = [&]() -> Measured {
    if (d == 0.0) return {car.e, car.theta, road.kappa_at(car.s)};
    // local frame at the car's foot point: x along the road tangent, y left
    const double px = d * std::cos(car.theta), py = car.e + d * std::sin(car.theta);
    double x = 0.0, y = 0.0, phi = 0.0, sigma = 0.0, prev = px;
    const double h = 0.002;
    for (int i = 0; i < 5000; ++i) {
      const double k = road.kappa_at(car.s + sigma + 0.5 * h);
      const double nx = x + h * std::cos(phi + 0.5 * k * h), ny = y + h * std::sin(phi + 0.5 * k * h);
      const double nphi = phi + k * h;
      const double dot = (px - nx) * std::cos(nphi) + (py - ny) * std::sin(nphi);
      if (dot <= 0.0) {
        // foot of P between the two samples
        const double f = prev / (prev - dot);
        const double fx = x + f * (nx - x), fy = y + f * (ny - y), fphi = phi + f * (nphi - phi);
        const double e_p = -(px - fx) * std::sin(fphi) + (py - fy) * std::cos(fphi);
        return {e_p, car.theta - fphi, road.kappa_at(car.s + sigma + f * h)};
      }
      x = nx, y = ny, phi = nphi, sigma += h, prev = dot;
    }
    return {car.e, car.theta, road.kappa_at(car.s)};
  };
  // measured once per tick that needs it
  int measured_tick = -1;
  Measured m{};
  auto at_tick = [&](int k) -> const Measured& {
    if (k != measured_tick) {
      m = measure();
      measured_tick = k;
    }
    return m;
  };
  const double dither_rad = loop.dither_rad;
  struct Frame { int deliver_tick; double stamp, theta, e, kappa; };
  std::deque<Frame> in_flight;
  bool have_frame = false;
  double hold_theta = 0.0, hold_e = 0.0;
  double delta = 0.0, tv = 0.0;
  double sq_tf = 0, sq_th = 0, sq_ef = 0, sq_eh = 0, sq_lat = 0, max_lat = 0;
  int n = 0;
  const int ticks = static_cast<int>(seconds * 1000.0);
  for (int k = 0; k <= ticks; ++k) {
    const double t = k * dt;
    if (k % 10 == 0) {
      const double imu_h = car.heading() + sn.imu_offset_rad + sn.imu_bias_radps * t +
                           noise(sn.imu_noise_rad);
      const double yaw_rate = v / car.wheelbase_m * std::tan(delta) + sn.imu_bias_radps;
      fusion.on_imu({t, wrap_pi(imu_h), yaw_rate});
      const double ticks_m = std::floor(car.travelled / sn.encoder_tick_m) * sn.encoder_tick_m;
      fusion.on_encoder({t, ticks_m, v});
    }
    if (k % sn.camera_period_ticks == 0) {
      const Measured& mk = at_tick(k);
      in_flight.push_back({k + sn.latency_ticks, t, mk.theta + noise(sn.sigma_theta_rad),
                           mk.e + noise(sn.sigma_e_m), mk.kappa + noise(sn.sigma_kappa_1pm)});
    }
    while (!in_flight.empty() && in_flight.front().deliver_tick <= k) {
      const Frame& fr = in_flight.front();
      fusion.on_vision(fr.stamp, fr.theta, fr.kappa, true, fr.e);
      hold_theta = fr.theta;
      hold_e = fr.e;
      have_frame = true;
      in_flight.pop_front();
    }
    if (k % 10 == 0) {
      const HeadingEstimate h = fusion.estimate(t);
      const LateralEstimate l = fusion.lateral_estimate(t);
      if (have_frame && h.valid && l.valid && t >= 1.0) {
        const Measured& mk = at_tick(k);
        sq_tf += std::pow(h.theta_rad - mk.theta, 2);
        sq_th += std::pow(hold_theta - mk.theta, 2);
        sq_ef += std::pow(l.offset_m - mk.e, 2);
        sq_eh += std::pow(hold_e - mk.e, 2);
        sq_lat += mk.e * mk.e;
        max_lat = std::max(max_lat, std::abs(mk.e));
        ++n;
      }
      double e_fb = at_tick(k).e, theta_fb = at_tick(k).theta;
      if (feedback == Feedback::Fused) {
        e_fb = l.valid ? l.offset_m : hold_e;
        theta_fb = h.valid ? h.theta_rad : hold_theta;
      } else if (feedback == Feedback::VisionHold) {
        e_fb = hold_e;
        theta_fb = hold_theta;
      }
      if (feedback == Feedback::Truth || have_frame) {
        const double before = delta;
        delta = control.step(0.01, e_fb, theta_fb, v);
        if (t >= 1.0) tv += std::abs(delta - before);
      }
      // a slow weave so the heading error moves (the open-loop estimator comparison)
      delta += dither_rad * std::sin(2.0 * kPi * 0.4 * t);
    }
    car.step(dt, v, delta, road);
  }
  LoopResult r;
  if (n == 0) return r;
  r.rms_theta_fused = std::sqrt(sq_tf / n);
  r.rms_theta_hold = std::sqrt(sq_th / n);
  r.rms_e_fused = std::sqrt(sq_ef / n);
  r.rms_e_hold = std::sqrt(sq_eh / n);
  r.rms_lateral = std::sqrt(sq_lat / n);
  r.max_lateral = max_lat;
  r.steer_variation_rad = tv;
  return r;
}

void print(const char* what, const LoopResult& r) {
  std::printf("[ figures  ] %s: heading rms fused %.4f rad, hold %.4f rad (ratio %.2f); "
              "offset rms fused %.4f m, hold %.4f m; car rms %.4f m, max %.4f m\n",
              what, r.rms_theta_fused, r.rms_theta_hold, r.rms_theta_fused / r.rms_theta_hold,
              r.rms_e_fused, r.rms_e_hold, r.rms_lateral, r.max_lateral);
}

TEST(HeadingFusionOnACar, TracksHeadingBetterThanHoldingTheLastFrameAt30Hz) {
  // the paper's claim for the multi-rate system: between late 30 Hz frames the IMU carries the
  // heading; the car weaves on a 1.2 m arc (driven from truth), vision measures 0.4 m ahead of
  // the rear axle with 0.02 rad / 8 mm / 0.1 /m noise, the gyro drifts at 0.02 rad/s, the
  // encoder has 5 mm ticks
  Sensors sn;  // 30 Hz, 60 ms latency
  const LoopResult r = simulate(arc_course(), sn, Feedback::Truth, 20.0, 1, Loop{.lookahead_m = 0.4, .dither_rad = 0.2});
  print("30 Hz, 60 ms", r);
  EXPECT_GT(r.rms_theta_hold, 0.02);
  EXPECT_LT(r.rms_theta_fused, 0.5 * r.rms_theta_hold);  // measured 0.41
  EXPECT_LT(r.rms_e_fused, 0.5 * r.rms_e_hold);          // measured 0.34
}

TEST(HeadingFusionOnACar, TracksHeadingBetterThanHoldingTheLastFrameAt10Hz) {
  Sensors sn;
  sn.camera_period_ticks = 100;
  sn.latency_ticks = 100;
  const LoopResult r = simulate(arc_course(), sn, Feedback::Truth, 20.0, 2, Loop{.lookahead_m = 0.4, .dither_rad = 0.2});
  print("10 Hz, 100 ms", r);
  EXPECT_GT(r.rms_theta_hold, 0.03);
  EXPECT_LT(r.rms_theta_fused, 0.55 * r.rms_theta_hold);  // measured 0.45
  EXPECT_LT(r.rms_e_fused, 0.5 * r.rms_e_hold);           // measured 0.33
}

TEST(HeadingFusionOnACar, DriftEstimateHelpsASlowCameraWithALowVisionGain) {
  // at 10 Hz the 0.02 rad/s gyro bias costs 2 mrad per frame, which a low vision gain lets
  // pile up to (1 - g) / g times that; estimating the drift from the innovations removes it
  Sensors sn;
  sn.camera_period_ticks = 100;
  sn.latency_ticks = 100;
  sn.imu_bias_radps = 0.05;
  Loop lp{.lookahead_m = 0.4, .dither_rad = 0.2, .fusion = {.vision_gain = 0.15, .lateral_gain = 0.3}};
  const LoopResult off = simulate(arc_course(), sn, Feedback::Truth, 20.0, 1, lp);
  lp.fusion.drift_gain = 0.15 * 0.15 / (2.0 - 0.15);
  const LoopResult on = simulate(arc_course(), sn, Feedback::Truth, 20.0, 1, lp);
  print("10 Hz, 0.05 rad/s bias, g 0.15, drift off", off);
  print("10 Hz, 0.05 rad/s bias, g 0.15, drift on", on);
  EXPECT_LT(on.rms_theta_fused, 0.9 * off.rms_theta_fused);
  EXPECT_LT(on.rms_theta_fused, 0.6 * on.rms_theta_hold);
}

// the S-course (1 m radius turns) at a 10 Hz camera, vision 0.4 m ahead of the rear axle
LoopResult closed_loop(Feedback fb, int latency_ms, const Loop& loop, int period_ms = 100) {
  Sensors sn;
  sn.camera_period_ticks = period_ms;
  sn.latency_ticks = latency_ms;
  return simulate(s_course(), sn, fb, 40.0, 3, loop);
}

void print_loop(const char* what, const LoopResult& fused, const LoopResult& hold,
                const LoopResult& truth) {
  std::printf("[ figures  ] %s: car rms fused %.4f m, hold %.4f m, truth %.4f m; "
              "max %.4f / %.4f / %.4f m\n", what, fused.rms_lateral, hold.rms_lateral,
              truth.rms_lateral, fused.max_lateral, hold.max_lateral, truth.max_lateral);
}

TEST(HeadingFusionOnACar, DefaultLoopStaysInLaneWithASlowLateCamera) {
  // default gains at 0.5 m/s: the loop is slow enough (tau 0.7 s) that a held 10 Hz frame
  // costs little; fused or held, the car stays within 2 cm of the midline. With 100 ms of
  // latency the fused loop is better; with 50 ms they are even (see the figures)
  const Loop lp{.lookahead_m = 0.4, .e0_m = 0.05};
  for (int latency_ms : {50, 100}) {
    const LoopResult fused = closed_loop(Feedback::Fused, latency_ms, lp);
    const LoopResult hold = closed_loop(Feedback::VisionHold, latency_ms, lp);
    const LoopResult truth = closed_loop(Feedback::Truth, latency_ms, lp);
    print_loop(latency_ms == 50 ? "0.5 m/s, 10 Hz, 50 ms" : "0.5 m/s, 10 Hz, 100 ms", fused, hold,
               truth);
    EXPECT_LT(fused.max_lateral, 0.02) << latency_ms;
    EXPECT_LT(hold.max_lateral, 0.03) << latency_ms;
    if (latency_ms == 100) {
      EXPECT_LT(fused.rms_lateral, 0.95 * hold.rms_lateral);
    }
  }
}

TEST(HeadingFusionOnACar, FusionPaysOffAtSpeedWithASlowLateCamera) {
  // the same gains at 1 m/s double the loop's bandwidth: the 150 ms of average age of a held
  // 10 Hz frame starts to cost, the fused estimate does not
  const Loop lp{.speed_mps = 1.0, .lookahead_m = 0.4, .e0_m = 0.05};
  const LoopResult fused = closed_loop(Feedback::Fused, 100, lp);
  const LoopResult hold = closed_loop(Feedback::VisionHold, 100, lp);
  const LoopResult truth = closed_loop(Feedback::Truth, 100, lp);
  print_loop("1 m/s, 10 Hz, 100 ms", fused, hold, truth);
  EXPECT_LT(fused.max_lateral, 0.05);
  EXPECT_LT(fused.rms_lateral, 0.8 * hold.rms_lateral);
}

TEST(HeadingFusionOnACar, KeepsAStiffLoopInLaneWhereHeldFramesDepart) {
  // a stiffer loop (tau = 0.35 s, rear-axle design at 0.5 m/s) driven at 1 m/s: with 10 Hz
  // frames 100 ms late, holding the last frame leaves the lane (|e| > 0.1 m) while the fused
  // estimates keep the car in it
  const double w = 1.0 / 0.35, L = 0.26, v_design = 0.5;
  ControllerConfig stiff;
  stiff.k_angle = (2.25 * w) * L / v_design;                          // 3.34 rad
  stiff.k_distance = (1.5 * w * w) * L / (v_design * v_design);       // 12.7 rad/m
  stiff.k_integral = (0.25 * w * w * w) * L / (v_design * v_design);  // 6.06 rad/(m s)
  const Loop lp{.speed_mps = 1.0, .lookahead_m = 0.2, .e0_m = 0.05, .controller = stiff};
  const LoopResult fused = closed_loop(Feedback::Fused, 100, lp);
  const LoopResult hold = closed_loop(Feedback::VisionHold, 100, lp);
  const LoopResult truth = closed_loop(Feedback::Truth, 100, lp);
  print_loop("stiff, 1 m/s, 10 Hz, 100 ms", fused, hold, truth);
  EXPECT_GT(hold.max_lateral, 0.1);
  EXPECT_LT(fused.max_lateral, 0.08);
  EXPECT_LT(fused.rms_lateral, 0.6 * hold.rms_lateral);
}

TEST(HeadingFusionOnACar, FullControllerTracksCloserThanDistanceOnly) {
  // the paper's Fig. 8 claim in this model: adding the angle term (and fusion) keeps the car
  // far closer to the midline than the distance-only first system, same gains otherwise
  const Loop full{.lookahead_m = 0.4, .e0_m = 0.05};
  Loop distance_only = full;
  distance_only.controller.distance_only = true;
  const LoopResult a = closed_loop(Feedback::Fused, 60, full, 33);
  const LoopResult b = closed_loop(Feedback::Fused, 60, distance_only, 33);
  std::printf("[ figures  ] 30 Hz, 60 ms: car rms full %.4f m (max %.4f), distance-only %.4f m "
              "(max %.4f)\n", a.rms_lateral, a.max_lateral, b.rms_lateral, b.max_lateral);
  EXPECT_LT(a.rms_lateral, 0.7 * b.rms_lateral);
  EXPECT_LT(a.rms_lateral, 0.03);
}

}  // namespace
}  // namespace auriga::stack
