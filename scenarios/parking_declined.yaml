# Parking declined (issue 14): the same zone as scenarios/parking.yaml, but every bay holds a
# car and the stretches between them (0.385 m, 0.96 car lengths) are all too short: the car maps
# the roadside for stack.parking.search_length_m beyond the sign, declines (event
# parking:declined), and drives on in its lane without touching anything.
name: parking_declined
seed: 1
duration_s: 30
track:
  source: preset
  preset: paper_fig8
  features:
    parking:
      - station_m: 2.0
        bay_count: 5
        cars: [{bay: 0}, {bay: 1}, {bay: 2}, {bay: 3}, {bay: 4}]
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
