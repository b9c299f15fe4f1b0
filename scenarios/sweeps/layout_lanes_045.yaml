# The lanes_045 layout over 10 generator seeds (issue 17): RMS and departures per seed.
name: layout_lanes_045
base: ../layouts/lanes_045.yaml
set: ["outputs.plot=false", "outputs.track_png=false"]
vary:
  - {key: track.seed, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}
metric: rms_lateral_m
goal: minimize
