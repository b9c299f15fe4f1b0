// Lateral controller of the AurigaBot V1 paper (section 2.2):
//   delta = -(K_distance * e + K_integral * integral(e) dt + K_angle * tan(theta))
// saturated to the steering limit, with anti-windup, a distance-only mode (the paper's first
// system, Fig. 8-A) and optional speed scaling of K_angle.
//
// Sign conventions (REP-103, as everywhere in the stack):
//   e      lateral offset of the car from the midline, m, positive = car LEFT of the midline;
//   theta  car heading minus road heading, rad, positive = car rotated LEFT of the road;
//   delta  front-wheel steering angle, rad, positive turns LEFT.
// All gains are positive numbers; the minus sign above is part of the law, so a car left of
// the midline (e > 0) or pointing left of the road (theta > 0) steers right (delta < 0).
//
// Default gains (1:10 car, v = 0.5 m/s, wheelbase L = 0.26 m). The paper measures e and theta
// at the camera's ground point, d ahead of the rear axle (theta against the road there); the
// defaults are designed for d = 0.4 m (camera ~0.2 m ahead of the rear axle, lane fit evaluated
// ~0.2-0.3 m ahead of the camera). Kinematic bicycle linearized about a straight road:
//   de/dt = v theta + (d v / L) delta,   dtheta/dt = (v / L) delta,   z = integral(e),
// and delta = -(K_d e + K_i z + K_a theta) give the closed loop
//   s^3 + (v / L)(K_a + d K_d) s^2 + (v / L)(v K_d + d K_i) s + (v^2 / L) K_i.
// Poles placed at -w, -w (critically damped pair, time constant tau = 1 / w = 0.7 s,
// w = 1.4286 rad/s) and a slow integral pole at -w / 4 = -0.357 rad/s:
//   (s + w)^2 (s + w/4) = s^3 + 3.214 s^2 + 3.061 s + 0.729, hence
//   K_i = 0.729 L / v^2                 = 0.76 rad/(m s),
//   K_d = (3.061 L / v - d K_i) / v     = 2.58 rad/m,
//   K_a = 3.214 L / v - d K_d           = 0.64 rad.
// On an arc of curvature kappa the PD part leaves the measured point at
// e_ss = (K_a d - L) kappa / K_d; K_a d = 0.257 ~ L makes that ~0 (the angle term acts as a
// curvature feedforward), and the integral removes what is left and servo trim.
// For another measuring point recompute with the same three lines: d = 0 (the rear axle) gives
// K_a = 1.67, K_d = 3.18, K_i = 0.76, but those leave e_ss = 0.18 kappa m at d = 0.5 m. At other
// speeds keep the polynomial: scale as above, or use speed_scaled_angle for the angle term.
// distance_only (K_a = 0) is damped by the look-ahead alone, zeta = d sqrt(K_d / L) / 2
// (0.63 at d = 0.4 m) before the integral lowers it: the weakly damped response of Fig. 8-A.
//
// Anti-windup: conditional integration plus a clamp. The integral is frozen while the output
// is saturated and integrating would push it further into saturation (it may still unwind),
// and the integral's share of the steering, |K_i * integral|, never exceeds integral_limit_rad.
//
// distance_only (the paper's first system): the K_angle term is off; the integral term stays,
// since the paper's first controller also fed only the distance error (P + I on e).
//
// Speed scaling: when enabled, the angle gain is K_angle * v / v_ref (v clamped to
// [0, max_speed_scale * v_ref]); K_angle * v * tan(theta) ~ K_angle * de/dt, the derivative
// action on the distance error the paper mentions.
#pragma once

namespace auriga::stack {

/// Settings of the lateral controller. Defaults: 1:10 car at 0.5 m/s, wheelbase 0.26 m, e and
/// theta measured 0.4 m ahead of the rear axle (derivation at the top of this header).
struct ControllerConfig {
  double k_distance = 2.58;          // rad/m, gain on the distance error e (>= 0)
  double k_integral = 0.76;          // rad/(m s), gain on the integral of e (>= 0)
  double k_angle = 0.64;             // rad, gain on tan(theta) (>= 0)
  double steer_limit_rad = 0.4363;   // rad, |delta| saturation (25 deg, the BFMC servo)
  double integral_limit_rad = 0.35;  // rad, bound on |K_integral * integral(e)| (arcs of radius >= 0.71 m)
  bool distance_only = false;        // the paper's first system: K_angle term off
  bool speed_scaled_angle = false;   // K_angle * v / reference_speed_mps instead of K_angle
  double reference_speed_mps = 0.5;  // m/s, v_ref of the speed scaling
  double max_speed_scale = 3.0;      // -, upper clamp of v / v_ref in the speed scaling
  double rate_hz = 100.0;            // Hz, control rate (the robot's microcontroller loop)
};

/// Throws std::invalid_argument "controller.field = value: rule" for the first broken rule.
void validate(const ControllerConfig& c);

template <class Ar>
void fields(Ar& ar, ControllerConfig& c) {
  ar("k_distance", c.k_distance, "rad/m", 0.0, 100.0, "gain on the distance error e");
  ar("k_integral", c.k_integral, "rad/(m s)", 0.0, 100.0, "gain on the integral of e");
  ar("k_angle", c.k_angle, "rad", 0.0, 100.0, "gain on tan(theta), theta = heading error");
  ar("steer_limit_rad", c.steer_limit_rad, "rad", 0.01, 1.5, "steering saturation |delta|");
  ar("integral_limit_rad", c.integral_limit_rad, "rad", 0.0, 1.5,
     "bound on the integral term's share of the steering");
  ar("distance_only", c.distance_only, "", 0, 1,
     "the paper's first system (Fig. 8-A): K_angle term off, P + I on the distance error");
  ar("speed_scaled_angle", c.speed_scaled_angle, "", 0, 1,
     "scale K_angle by v / reference_speed_mps (derivative-like action)");
  ar("reference_speed_mps", c.reference_speed_mps, "m/s", 0.01, 20.0, "v_ref of the speed scaling");
  ar("max_speed_scale", c.max_speed_scale, "", 0.0, 100.0, "upper clamp of v / v_ref");
  ar("rate_hz", c.rate_hz, "Hz", 1.0, 10000.0, "control rate");
}

/// One step's terms, for telemetry. Each term is already signed as it enters delta.
struct ControllerTerms {
  double distance_term_rad = 0.0;  // -K_distance * e
  double integral_term_rad = 0.0;  // -K_integral * integral(e) (after clamping)
  double angle_term_rad = 0.0;     // -K_angle_eff * tan(theta) (0 in distance_only mode)
  double k_angle_eff = 0.0;        // rad, angle gain actually used (after speed scaling)
  double integral_m_s = 0.0;       // m s, integral of e
  double unsaturated_rad = 0.0;    // sum of the terms before saturation
  double steer_rad = 0.0;          // output, saturated
  bool saturated = false;          // |unsaturated| > steer_limit_rad
  bool integrating = false;        // the integral was updated this step (anti-windup)
  bool input_valid = true;         // false: non-finite e/theta/dt; the last output was held
};

/// PID-like lateral controller. Model (config) apart from state; never throws in step().
class LateralController {
 public:
  /// Throws std::invalid_argument when the config fails validate() (load time, not per frame).
  explicit LateralController(const ControllerConfig& config = {});

  /// One control step: dt in s (> 0; dt <= 0 only evaluates), e in m, theta in rad,
  /// speed in m/s (used only by the speed scaling). Returns the saturated steering in rad.
  /// Non-finite inputs hold the last output and leave the state untouched.
  double step(double dt_s, double e_m, double theta_rad, double speed_mps);

  /// Clears the integral and the last output.
  void reset();

  /// The terms of the last step().
  const ControllerTerms& terms() const { return terms_; }
  const ControllerConfig& config() const { return config_; }
  /// Nominal control period, s (1 / rate_hz).
  double period_s() const { return 1.0 / config_.rate_hz; }

 private:
  ControllerConfig config_;
  double integral_m_s_ = 0.0;
  ControllerTerms terms_;
};

}  // namespace auriga::stack
