# Parking (the paper's section 3.3.2, issue 14): the car drives the first straight of the
# paper_fig8 course, sees the parking sign (classic detector + distance calibration), maps the
# roadside with its right time-of-flight sensor and the encoder, skips the first stretch between
# parked cars (0.515 m: too short for the car and its margins), parks in the next one (0.78 m,
# 1.95 car lengths), waits, leaves and drives on through the curve.
# metrics.json gains `parking`; timeseries.csv's `parking_phase` column and `events` (and
# events.csv) follow the procedure; fig11_parking_map.png and fig12_parking_path.png are the
# paper's Figs. 11 and 12. The zone is a BFMC one (track.features.parking: five 76.5 cm bays from
# station 2.0, the parking sign 0.30 m before it); cars in bays 0, 1, 3 (moved 0.26 m back) and 4.
name: parking
seed: 1
duration_s: 60
track:
  source: preset
  preset: paper_fig8
  features:
    parking:
      - station_m: 2.0
        bay_count: 5
        cars:
          - {bay: 0}
          - {bay: 1, offset_long_m: 0.13}
          - {bay: 3, offset_long_m: -0.26}
          - {bay: 4}
start:
  station_m: 0.3
sim:
  sensors:
    # the AurigaBot's four VL53L1X-like sensors (the defaults), listed so that sweeps can vary them
    range:
      - {name: front, x_m: 0.33, y_m: 0.0, yaw_rad: 0.0}
      - {name: rear, x_m: -0.07, y_m: 0.0, yaw_rad: 3.14159265}
      - {name: left, x_m: 0.13, y_m: 0.095, yaw_rad: 1.57079633}
      - {name: right, x_m: 0.13, y_m: -0.095, yaw_rad: -1.57079633}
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
