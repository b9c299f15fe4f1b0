# K_distance x K_angle on the paper_fig8 course (25 runs, 30 s each).
name: paper_gains
base: ../paper_fig8_full.yaml
set: ["duration_s=30", "outputs.plot=false"]
vary:
  - {key: stack.controller.k_distance, from: 1.0, to: 5.0, count: 5}
  - {key: stack.controller.k_angle, from: 0.5, to: 2.5, count: 5}
metric: rms_lateral_m
goal: minimize
