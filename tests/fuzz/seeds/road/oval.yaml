# AurigaSim road: centerline primitives from a start pose, and the lane layout (SI units)
name: "oval"
closed: true
start: {x_m: 0, y_m: 0, heading_rad: 0}
layout:
  lane_count: 2
  lane_width_m: 0.35
  driving_lane: 0
  markings:
    - {style: solid, width_m: 0.02, dash_on_m: 0.045, dash_off_m: 0.045}
    - {style: dashed, width_m: 0.02, dash_on_m: 0.045, dash_off_m: 0.045}
    - {style: solid, width_m: 0.02, dash_on_m: 0.045, dash_off_m: 0.045}
segments:
  - {kind: line, length_m: 3}
  - {kind: clothoid, length_m: 0.4, curvature_start_1pm: 0, curvature_end_1pm: 0.6666666666666666}
  - {kind: arc, length_m: 4.312388980384689, curvature_1pm: 0.6666666666666666}
  - {kind: clothoid, length_m: 0.4, curvature_start_1pm: 0.6666666666666666, curvature_end_1pm: 0}
  - {kind: line, length_m: 3}
  - {kind: clothoid, length_m: 0.4, curvature_start_1pm: 0, curvature_end_1pm: 0.6666666666666666}
  - {kind: arc, length_m: 4.312388980384689, curvature_1pm: 0.6666666666666666}
  - {kind: clothoid, length_m: 0.4, curvature_start_1pm: 0.6666666666666666, curvature_end_1pm: 0}
