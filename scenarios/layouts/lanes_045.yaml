# A generated BFMC-style loop with 0.45 m lanes: the stack's lane width comes from the road.
# Sweep: scenarios/sweeps/layout_lanes_045.yaml.
name: lanes_045
seed: 7
duration_s: 30
track:
  source: generated
  seed: 1
  generator:
    min_radius_m: 0.6
    max_radius_m: 1.5
    min_length_m: 14
    max_length_m: 24
    layout: {lane_count: 2, lane_width_m: 0.45}
