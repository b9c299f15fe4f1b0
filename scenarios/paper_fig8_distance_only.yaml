# The paper's first system (Fig. 8-A): the distance error is the only feedback (P + I on e),
# read where the paper reads it, at the bottommost point of the fitted ideal path (the bottom
# row of the bird's-eye view, 0.3 m ahead of the camera), vision alone. Same course, start and
# 50 s as paper_fig8_full.yaml. Its gains: with the measuring point d = 0.5 m ahead of the rear
# axle the P loop s^2 + (v d / L) K_d s + (v^2 / L) K_d is damped by the look-ahead alone;
# K_d = 2.0 rad/m gives zeta ~ 0.7, and a slow integral (K_i = 0.3) removes the servo bias.
name: paper_fig8_distance_only
seed: 1
duration_s: 50
track:
  source: preset
  preset: paper_fig8
start:
  station_m: 0.0
stack:
  cruise_speed_mps: 0.5
  feedback: vision
  measure_at_x_m: -1
  controller:
    distance_only: true
    k_distance: 2.0
    k_integral: 0.3
