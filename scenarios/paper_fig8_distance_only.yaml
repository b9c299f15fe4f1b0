# The paper's first system (Fig. 8-A): the distance error is the only feedback (P + I on e),
# same course, start and 50 s as paper_fig8_full.yaml.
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
  controller:
    distance_only: true
