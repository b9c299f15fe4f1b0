# Curves of radius 1.0 down to 0.4 m (the paper's Fig. 7 course) with the ribbon tracker.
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
