# AurigaSim road: centerline primitives from a start pose, and the lane layout (SI units)
name: "sharp_turns"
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
  - {kind: line, length_m: 1.2445156931269308}
  - {kind: clothoid, length_m: 0.2, curvature_start_1pm: 0, curvature_end_1pm: 1}
  - {kind: arc, length_m: 1.3707963267948966, curvature_1pm: 1}
  - {kind: clothoid, length_m: 0.2, curvature_start_1pm: 1, curvature_end_1pm: 0}
  - {kind: line, length_m: 2.9716712722500267}
  - {kind: clothoid, length_m: 0.2, curvature_start_1pm: 0, curvature_end_1pm: 1.25}
  - {kind: arc, length_m: 1.0566370614359173, curvature_1pm: 1.25}
  - {kind: clothoid, length_m: 0.2, curvature_start_1pm: 1.25, curvature_end_1pm: 0}
  - {kind: line, length_m: 2.510968613746139}
  - {kind: clothoid, length_m: 0.2, curvature_start_1pm: 0, curvature_end_1pm: 1.6666666666666667}
  - {kind: arc, length_m: 0.4283185307179585, curvature_1pm: 1.6666666666666667}
  - {kind: clothoid, length_m: 0.2, curvature_start_1pm: 1.6666666666666667, curvature_end_1pm: 0}
  - {kind: line, length_m: 2.09700500286922}
  - {kind: clothoid, length_m: 0.2, curvature_start_1pm: 0, curvature_end_1pm: 2}
  - {kind: arc, length_m: 0.3235987755982988, curvature_1pm: 2}
  - {kind: clothoid, length_m: 0.2, curvature_start_1pm: 2, curvature_end_1pm: 0}
  - {kind: line, length_m: 2.0860363891230813}
  - {kind: clothoid, length_m: 0.2, curvature_start_1pm: 0, curvature_end_1pm: 2.5}
  - {kind: arc, length_m: 0.21887902047863905, curvature_1pm: 2.5}
  - {kind: clothoid, length_m: 0.2, curvature_start_1pm: 2.5, curvature_end_1pm: 0}
  - {kind: line, length_m: 1.2445156931269308}
