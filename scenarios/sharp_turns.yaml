# Curves of centerline radius 1.0 down to 0.4 m (the paper's Fig. 7 course) with the ribbon
# tracker, at 0.4 m/s, with the default controller (errors read at the camera's ground point).
# Session 1 had to read the errors at the bottom row of the bird's-eye view here: the parabola
# y(x), read 0.3 m behind its data, lost the lane on the 0.4 m turn. Fitted in a frame along the
# lanes (stack.lanes.fit.rotate_above_rad, on by default) the default reading stays in lane.
name: sharp_turns
seed: 3
duration_s: 40
track:
  source: preset
  preset: sharp_turns
stack:
  cruise_speed_mps: 0.4
  lanes:
    tracker: ribbon
