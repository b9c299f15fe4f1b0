# The parking sweep of issue 14: 100 seeded variations of scenarios/parking.yaml's second
# stretch (the one the car parks in): its length from 1.1 to 2.0 car lengths (0.44-0.80 m between
# the neighbours, set by how far the car ahead, in bay 3, is moved back), the neighbours' lateral
# offsets (+-3 cm) and yaw (+-3.4 deg), the side sensor's noise, ToF dropouts and spikes (every
# sensor), and the search and approach speeds. The first stretch (0.515 m, 1.29 car lengths) stays
# too short in every run. Chart: scripts/parking-chart (docs/results.md).
#   aurigasim sweep scenarios/sweeps/parking_gaps.yaml --jobs 2
name: parking_gaps
base: ../parking.yaml
set: ["duration_s=75", "outputs.plot=false", "outputs.track_png=false"]
vary:
  - {key: "track.features.parking[0].cars[2].offset_long_m", random: true, min: -0.60, max: -0.24}
  - {key: "track.features.parking[0].cars[1].offset_lat_m", random: true, min: -0.03, max: 0.03}
  - {key: "track.features.parking[0].cars[2].offset_lat_m", random: true, min: -0.03, max: 0.03}
  - {key: "track.features.parking[0].cars[1].yaw_deg", random: true, min: -3.4, max: 3.4}
  - {key: "track.features.parking[0].cars[2].yaw_deg", random: true, min: -3.4, max: 3.4}
  - {key: "sim.sensors.range[3].noise_m", random: true, min: 0.002, max: 0.015}
  - {key: sim.sensors.faults.range.dropout_probability, random: true, min: 0.0, max: 0.1}
  - {key: sim.sensors.faults.range.spike_probability, random: true, min: 0.0, max: 0.02}
  - {key: stack.parking.search_speed_mps, random: true, min: 0.15, max: 0.35}
  - {key: stack.parking.approach_speed_mps, random: true, min: 0.15, max: 0.35}
samples: 100
seed: 14
metric: parking.parked
goal: maximize
