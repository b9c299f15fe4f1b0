# ToF faults on a full zone (issue 16: "ToF spikes do not create phantom parking gaps"): the zone
# of scenarios/parking_declined.yaml (every bay taken, 0.385 m between cars: no stretch holds
# the car) mapped by a faulty side sensor: 10 % of the readings are spikes (valid, uniform over
# the sensor's range), 10 % are lost, and the readings stick for 0.5 s (the last one repeats)
# at 6 s, while the car passes the third car. A spike or a dropout on a car reads as free
# roadside; the mapper's glitch interpolation (runs shorter than glitch_length_m) must keep
# every car whole, so no free stretch fits and the car declines and drives on, 0 contacts.
# The fault times are events (fault:tof_spike:s3, fault:tof_dropout:s3, fault:tof_stuck...).
name: parking_tof_faults
seed: 16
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
        spike_probability: 0.10
        dropout_probability: 0.10
        stuck_start_s: 6.0
        stuck_duration_s: 0.5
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
