# The parking sweep of issue 14: 100 seeded variations of scenarios/parking.yaml's second
# stretch (the one the car parks in): its length from 1.1 to 2.0 car lengths (0.44-0.80 m between
# the neighbours, set by the station of the car ahead, props[3]), the neighbours' lateral offsets
# (+-3 cm) and yaw (+-3.4 deg), the side sensor's noise, ToF dropouts and spikes (every sensor),
# and the search and approach speeds. The first stretch (0.52 m, 1.3 car lengths) stays too short
# in every run. Chart: scripts/parking-chart (docs/results.md).
#   aurigasim sweep scenarios/sweeps/parking_gaps.yaml --jobs 2
name: parking_gaps
base: ../parking.yaml
set: ["duration_s=50", "outputs.plot=false", "outputs.track_png=false"]
vary:
  - {key: "props[3].station_m", random: true, min: 4.1375, max: 4.4975}
  - {key: "props[2].offset_m", random: true, min: -0.585, max: -0.525}
  - {key: "props[3].offset_m", random: true, min: -0.585, max: -0.525}
  - {key: "props[2].yaw_rad", random: true, min: -0.06, max: 0.06}
  - {key: "props[3].yaw_rad", random: true, min: -0.06, max: 0.06}
  - {key: "sim.sensors.range[3].noise_m", random: true, min: 0.002, max: 0.015}
  - {key: sim.sensors.faults.range.dropout_probability, random: true, min: 0.0, max: 0.1}
  - {key: sim.sensors.faults.range.spike_probability, random: true, min: 0.0, max: 0.02}
  - {key: stack.parking.search_speed_mps, random: true, min: 0.15, max: 0.35}
  - {key: stack.parking.approach_speed_mps, random: true, min: 0.15, max: 0.35}
samples: 100
seed: 14
metric: parking.parked
goal: maximize
