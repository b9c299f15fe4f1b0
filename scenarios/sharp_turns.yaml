# Curves of radius 1.0 down to 0.4 m (the paper's Fig. 7 course) with the ribbon tracker.
# On curves this tight the errors are read where the paper reads them, at the bottom row of
# the bird's-eye view (0.3 m ahead of the camera), with the gains of control.hpp's derivation
# for that lever arm (d = 0.505 m: K_d 2.418, K_i 0.758, K_a 0.45): extrapolating the fit back
# to the camera (the default) loses the lane on the 0.4 m turn.
name: sharp_turns
seed: 3
duration_s: 40
track:
  source: preset
  preset: sharp_turns
stack:
  cruise_speed_mps: 0.4
  measure_at_x_m: -1
  fusion: {lever_arm_m: 0.505}
  controller: {k_distance: 2.418, k_integral: 0.758, k_angle: 0.45}
  lanes:
    tracker: ribbon
