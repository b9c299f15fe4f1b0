# A generated single-lane loop: two solid lines, no centre line (issue 17). The stack reads the
# lane's geometry from the road (stack_lanes_from_road: no dashed side here) and keeps each
# marking's identity across frames, so the one marking left in view on a tight left turn is not
# taken for the other. Sweep over 10 generator seeds: scenarios/sweeps/layout_single_lane.yaml.
name: single_lane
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
    layout: {lane_count: 1}
