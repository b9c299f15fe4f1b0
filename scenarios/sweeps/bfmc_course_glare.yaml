# The BFMC course (issue 15) under low sun only, over 20 seeds: the preset where the lane
# estimate once jumped at the curve exit after the parking zone (seed 19 before the fit kept a
# marking through a one-step wobble of the ribbon, stack.lanes.fit.heading_skip_steps). Target:
# rules_broken 0 and collisions 0 in every run. About 20 minutes with `--jobs 2`.
name: bfmc_course_glare
base: ../bfmc_course.yaml
set: ["outputs.plot=false", "outputs.track_png=false", "lighting.preset=low_sun_glare"]
repeats: 20
seed: 1
metric: rules_broken
goal: minimize
