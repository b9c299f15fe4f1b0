# A first look in well under a minute: the paper's final system (as paper_fig8_full.yaml) on
# the paper_fig8 course, started 1.8 m before the first curve so that 15 s at 0.5 m/s drive
# the last of the straight, the whole left curve (stations 8.33 to 12.50 m: R = 1.2 m with
# 0.4 m clothoids) and the start of the next straight. A run from station 0, as in
# paper_fig8_full.yaml, reaches that curve only after 16.7 s.
#   aurigasim run scenarios/quickstart.yaml      -> out/quickstart/midline_error.png, track.png
name: quickstart
seed: 1
duration_s: 15
track:
  source: preset
  preset: paper_fig8
start:
  station_m: 6.5
stack:
  cruise_speed_mps: 0.5
  feedback: fused
  controller:
    distance_only: false
