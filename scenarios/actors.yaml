# Actors on the first straight of paper_fig8 (8.33 m): a pedestrian doll crosses the road at
# station 3 m ahead of the car and back again after it passed; a stopped car (a box sized like
# the robot) stands in the driving lane at station 7 m. The stack has no behaviour layer on
# this branch, so the car drives into the stopped car at ~13 s: metrics.json counts the
# collision and lists it under "contacts" with its closing speed and impulse; actors.csv holds
# the pedestrian's ground truth (pose, walking, on the road, in the driving lane).
#   aurigasim run scenarios/actors.yaml --video   -> out/actors/camera.mp4, actors.csv, metrics.json
name: actors
seed: 1
duration_s: 15
track:
  source: preset
  preset: paper_fig8
start:
  station_m: 0.0
stack:
  cruise_speed_mps: 0.5
  feedback: fused
  controller:
    distance_only: false
actors:
  pedestrians:
    - id: 40
      station_m: 3.0
      from_offset_m: -0.55   # beyond the right edge of the road (half width 0.37 m)
      to_offset_m: 0.55      # beyond the left edge
      schedule_s: [0.5, 8.0] # across at 0.5 s (clear of the right lane at ~2.9 s), back at 8 s
      speed_mps: 0.25
  obstacles:
    - id: 30
      station_m: 7.0         # centre of the stopped car, in the driving lane's centre
