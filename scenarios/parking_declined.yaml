# Parking declined (issue 14): the same zone as scenarios/parking.yaml, but every bay holds a
# car and the stretches between them (0.365 m, 0.9 car lengths) are all too short: the car maps
# the roadside for stack.parking.search_length_m beyond the sign, declines (event
# parking:declined), and drives on in its lane without touching anything.
name: parking_declined
seed: 1
duration_s: 30
track:
  source: preset
  preset: paper_fig8
start:
  station_m: 0.3
stack:
  cruise_speed_mps: 0.4
  signs:
    enabled: true
    backend: classic
    model: ../stack/models/signs_classic.yml.gz
    rate_hz: 10
    distance:
      file: ../stack/models/sign_distance.yml
  parking:
    enabled: true
props:
  - {kind: sign, id: 1, sign: parking, station_m: 1.8, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: box, id: 11, station_m: 2.3825, offset_m: -0.555, length_m: 0.40, width_m: 0.19, height_m: 0.12}
  - {kind: box, id: 12, station_m: 3.1475, offset_m: -0.555, length_m: 0.40, width_m: 0.19, height_m: 0.12}
  - {kind: box, id: 13, station_m: 3.9125, offset_m: -0.555, length_m: 0.40, width_m: 0.19, height_m: 0.12}
  - {kind: box, id: 14, station_m: 4.6775, offset_m: -0.555, length_m: 0.40, width_m: 0.19, height_m: 0.12}
  - {kind: box, id: 15, station_m: 5.4425, offset_m: -0.555, length_m: 0.40, width_m: 0.19, height_m: 0.12}
  - {kind: box, id: 16, station_m: 6.2075, offset_m: -0.555, length_m: 0.40, width_m: 0.19, height_m: 0.12}
