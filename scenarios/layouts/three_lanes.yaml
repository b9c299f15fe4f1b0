# A generated three-lane road driven in the middle lane (both of its markings dashed, so the
# stack has no dashed side to tell them by; the lane identity across frames does).
# Sweep: scenarios/sweeps/layout_three_lanes.yaml.
name: three_lanes
seed: 7
duration_s: 30
track:
  source: generated
  seed: 1
  generator:
    min_radius_m: 0.8
    max_radius_m: 2.0
    min_length_m: 16
    max_length_m: 30
    layout: {lane_count: 3, driving_lane: 1}
