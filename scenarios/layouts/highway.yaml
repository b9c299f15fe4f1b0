# The BFMC highway layout (0.37 m lanes, 4 cm lines, 9/9 cm dashes) on a generated loop of wide
# curves, at 0.9 m/s. Sweep: scenarios/sweeps/layout_highway.yaml.
name: highway
seed: 7
duration_s: 30
track:
  source: generated
  seed: 1
  generator:
    min_radius_m: 1.2
    max_radius_m: 3.0
    min_length_m: 20
    max_length_m: 36
    max_straight_m: 4
    layout:
      lane_count: 2
      lane_width_m: 0.37
      markings:
        - {style: solid, width_m: 0.04}
        - {style: dashed, width_m: 0.04, dash_on_m: 0.09, dash_off_m: 0.09}
        - {style: solid, width_m: 0.04}
stack:
  cruise_speed_mps: 0.9
