# A sweep to try in a minute or two: K_distance x K_angle, 2 x 2 runs of the quickstart scenario
# (15 s through the first curve of the paper_fig8 course) at a 320x240 camera.
#   aurigasim sweep scenarios/sweeps/quickstart_gains.yaml --jobs 2   -> out/sweeps/quickstart_gains
name: quickstart_gains
base: ../quickstart.yaml
set: ["camera.width_px=320", "camera.height_px=240", "outputs.plot=false", "outputs.track_png=false"]
vary:
  - {key: stack.controller.k_distance, values: [3.0, 5.0]}
  - {key: stack.controller.k_angle, values: [1.0, 1.5]}
metric: rms_lateral_m
goal: minimize
