# A side ToF stuck at "no return" for a car length (issue 16): the full zone of
# scenarios/parking_declined.yaml (every bay taken, 0.385 m between cars: no stretch holds the car)
# and every ToF stuck for 1.6 s (0.40 m at the search speed, a car length) from 9.44 s, while the
# side sensor is 0.15 m into the space before the third car: it reads "no echo" until it is
# 0.40 m on, most of the way along that car. The map shows a free stretch of 0.63 m (1.6 car
# lengths, a gap) and, beyond it, the rest of the car, 0.13 m between two free stretches: shorter
# than any car (a whole one maps 0.31 m). The stack names the gap suspect (event
# parking:gap_suspect), searches on, declines at the zone's end and drives on, 0 contacts. With
# the check off (--set stack.parking.short_car_m=0) the phantom gap is taken and the car reverses
# into the third car.
name: parking_tof_stuck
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
sim:
  sensors:
    faults:
      range:
        stuck_start_s: 9.44
        stuck_duration_s: 1.6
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
