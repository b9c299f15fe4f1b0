# Beyond the edge of paper_gains.yaml (whose best, K_distance 5 / K_angle 1.5, lay on the grid's
# edge): K_distance 3..11 x K_angle 0.5..3.5 on the paper_fig8 course (35 runs, 30 s each).
name: paper_gains_high
base: ../paper_fig8_full.yaml
set: ["duration_s=30", "outputs.plot=false"]
vary:
  - {key: stack.controller.k_distance, from: 3.0, to: 11.0, count: 5}
  - {key: stack.controller.k_angle, from: 0.5, to: 3.5, count: 7}
metric: rms_lateral_m
goal: minimize
