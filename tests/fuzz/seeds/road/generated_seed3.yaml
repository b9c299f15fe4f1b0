# AurigaSim road: centerline primitives from a start pose, and the lane layout (SI units)
name: "seed_3"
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
  - {kind: line, length_m: 0.25662176698949996}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: 0, curvature_end_1pm: 1.0970982210255003}
  - {kind: arc, length_m: 1.3677159810890058, curvature_1pm: 1.0970982210255003}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: 1.0970982210255003, curvature_end_1pm: 0}
  - {kind: line, length_m: 0.6786311889931455}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: 0, curvature_end_1pm: 0.6059039493472931}
  - {kind: arc, length_m: 1.4196964331415591, curvature_1pm: 0.6059039493472931}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: 0.6059039493472931, curvature_end_1pm: 0}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: 0, curvature_end_1pm: -1.0639359230555998}
  - {kind: arc, length_m: 0.21232326868912338, curvature_1pm: -1.0639359230555998}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: -1.0639359230555998, curvature_end_1pm: 0}
  - {kind: line, length_m: 1.4596672396159522}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: 0, curvature_end_1pm: 1.2905576527481868}
  - {kind: arc, length_m: 2.1554089512070598, curvature_1pm: 1.2905576527481868}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: 1.2905576527481868, curvature_end_1pm: 0}
  - {kind: line, length_m: 1.663334638991005}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: 0, curvature_end_1pm: -0.7202868249859677}
  - {kind: arc, length_m: 0.8685008362949809, curvature_1pm: -0.7202868249859677}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: -0.7202868249859677, curvature_end_1pm: 0}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: 0, curvature_end_1pm: 1.0120375785843032}
  - {kind: arc, length_m: 1.3100729060365577, curvature_1pm: 1.0120375785843032}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: 1.0120375785843032, curvature_end_1pm: 0}
  - {kind: line, length_m: 0.25662176698949996}
