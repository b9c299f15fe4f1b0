# Parking (the paper's section 3.3.2, issue 14): the car drives the first straight of the
# paper_fig8 course, sees the parking sign (classic detector + distance calibration), maps the
# roadside with its right time-of-flight sensor and the encoder, skips the first stretch between
# parked cars (0.52 m: too short for the car and its margins), parks in the next one (0.78 m,
# 1.95 car lengths), waits, leaves and drives on through the curve.
# metrics.json gains `parking`; timeseries.csv's `parking_phase` column and `events` follow the
# procedure; fig11_parking_map.png and fig12_parking_path.png are the paper's Figs. 11 and 12.
# The bays are BFMC's (76.5 cm long, one lane deep beyond the right marking, from station 2.0 on);
# the parked cars are boxes the size of the robot, in bays 0, 1 and 3.
name: parking
seed: 1
duration_s: 60
track:
  source: preset
  preset: paper_fig8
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
props:
  - {kind: sign, id: 1, sign: parking, station_m: 1.8, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: box, id: 11, station_m: 2.3825, offset_m: -0.555, length_m: 0.40, width_m: 0.19, height_m: 0.12}
  - {kind: box, id: 12, station_m: 3.2975, offset_m: -0.555, length_m: 0.40, width_m: 0.19, height_m: 0.12}
  - {kind: box, id: 14, station_m: 4.4775, offset_m: -0.555, length_m: 0.40, width_m: 0.19, height_m: 0.12}
