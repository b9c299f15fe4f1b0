# Every sign class along a generated loop: the nine BFMC signs right of the lane (face 6 x 6 cm,
# centre 20 cm high, facing the car) and three traffic lights (red, yellow, green), with the
# classic detector and the distance calibration shipped in stack/models/. metrics.json gains
# `signs` (event recall and precision, distance error at first detection) and timeseries.csv the
# nearest sign in view (`sign_truth`) beside what the stack saw (`signs_seen`).
# Regenerate the model and the calibration: see docs/signs.md.
name: signs_course
seed: 3
duration_s: 40
track:
  source: generated
  seed: 12
stack:
  signs:
    enabled: true
    backend: classic
    model: ../stack/models/signs_classic.yml.gz
    rate_hz: 10
    distance:
      file: ../stack/models/sign_distance.yml
props:
  - {kind: sign, id: 1, sign: stop, station_m: 1.5, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 2, sign: parking, station_m: 3.0, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 3, sign: priority, station_m: 4.5, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 4, sign: crosswalk, station_m: 6.0, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 5, sign: highway_entrance, station_m: 7.5, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 6, sign: highway_exit, station_m: 9.0, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 7, sign: roundabout, station_m: 10.5, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 8, sign: one_way, station_m: 12.0, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 9, sign: no_entry, station_m: 13.5, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: traffic_light, id: 10, light: red, station_m: 15.0, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: traffic_light, id: 11, light: yellow, station_m: 16.5, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: traffic_light, id: 12, light: cycle, cycle_s: [3, 3, 1], station_m: 18.0, offset_m: -0.42,
     yaw_rad: 3.14159}
