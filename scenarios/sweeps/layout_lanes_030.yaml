# The lanes_030 layout in every lighting preset over 10 generator seeds (issue 17): 50 runs, RMS,
# departures and failsafe stops per run; heatmap.png shows RMS over lighting x seed.
name: layout_lanes_030
base: ../layouts/lanes_030.yaml
set: ["outputs.plot=false", "outputs.track_png=false"]
vary:
  - {key: lighting.preset, values: [nominal, dim, bright, low_sun_glare, coloured]}
  - {key: track.seed, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}
metric: rms_lateral_m
goal: minimize
