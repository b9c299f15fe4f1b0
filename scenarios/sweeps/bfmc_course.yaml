# The BFMC course (issue 15) over 20 seeds in every lighting preset: 100 runs of 130 s. The
# seed drives the sensor noise, the renderer's noise and the light's cycle is fixed, so each
# run meets the same course with other noise. Target: rules_broken 0 and collisions 0 in every
# run (results.csv has both and each rule's flag). About 90 s of wall time per run on one core
# of the 2-core development machine under load (about 25 s on an idle core: session 10 ran
# the 100 with `--jobs 1` in 43 min beside two other jobs).
name: bfmc_course
base: ../bfmc_course.yaml
set: ["outputs.plot=false", "outputs.track_png=false"]
vary:
  - {key: lighting.preset, values: [nominal, dim, bright, low_sun_glare, coloured]}
repeats: 20
seed: 1
metric: rules_broken
goal: minimize
