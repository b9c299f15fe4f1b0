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
// Default gains (1:10 car, v = 0.5 m/s, wheelbase L = 0.26 m), from the kinematic bicycle
// linearized about a straight road at the rear axle:
//   de/dt = v sin(theta) ~ v theta,   dtheta/dt = (v / L) tan(delta) ~ (v / L) delta.
// With delta = -(K_d e + K_i z + K_a theta), z = integral(e), the closed loop in z is
//   s^3 + (v K_a / L) s^2 + (v^2 K_d / L) s + (v^2 K_i / L).
// Poles placed at -w, -w (critically damped pair, time constant tau = 1 / w = 0.7 s,
// w = 1.4286 rad/s) and a slow integral pole at -w / 4 = -0.357 rad/s:
//   (s + w)^2 (s + w/4) = s^3 + 3.214 s^2 + 3.061 s + 0.729, hence
//   K_a = 3.214 L / v   = 1.67 rad,
//   K_d = 3.061 L / v^2 = 3.18 rad/m,
//   K_i = 0.729 L / v^2 = 0.76 rad/(m s)   (integral time K_d / K_i = 4.2 s).
// Without the integral (K_i = 0) the same K_a, K_d give poles -1.61 +- 0.69j rad/s.
// The integral removes slow biases: servo trim, and the steady offset on an arc of curvature
// kappa, e_ss = -L kappa / K_d (0.08 m at kappa = 1 /m) with a PD law.
// Measuring point: the paper measures e and theta at the camera's ground point, d ahead of the
// rear axle (theta then against the road there). The same linearization gives, on a straight,
//   s^2 + (v / L)(K_a + d K_d) s + v^2 K_d / L     (PD part),
// so d adds d * K_d of damping, and on an arc of curvature kappa the PD offset of that point is
// (K_a d - L) kappa / K_d: the angle term acts as a curvature feedforward when K_a d ~ L. For a
// large d (0.4 m and more) lower K_a to about (2 w L / v - d K_d) to keep zeta near 1.
// At other speeds the loop scales: keep v K_a and v^2 K_d constant, or use
// speed_scaled_angle for the angle term.
// distance_only with these gains (K_a = 0) is damped by that look-ahead alone,
// zeta = d K_d sqrt(1 / (4 L K_d)) (0.35 at d = 0.2 m), less with the integral: the weakly
// damped response of the paper's Fig. 8-A. Give it its own gains in the scenario if needed.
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

/// Settings of the lateral controller. Defaults: 1:10 car at 0.5 m/s, wheelbase 0.26 m
/// (derivation at the top of this header).
struct ControllerConfig {
  double k_distance = 3.18;          // rad/m, gain on the distance error e (>= 0)
  double k_integral = 0.76;          // rad/(m s), gain on the integral of e (>= 0)
  double k_angle = 1.67;             // rad, gain on tan(theta) (>= 0)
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
