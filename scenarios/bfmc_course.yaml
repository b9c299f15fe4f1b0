# One generated BFMC-style lap with every decision of the behaviour layer (docs/stack.md,
# "Behaviour"): a stop sign (stand >= 3 s at its line), a crosswalk sign (slow through the zone),
# a cycling traffic light, priority / roundabout / one-way / no-entry signs (recorded), a highway
# stretch between an entrance and an exit sign (cruise 0.7 m/s), a parking sign with parked
# cars beside the lane (recorded: the stack has no parking sequence yet) and a stopped car in
# the lane at the end (stop and wait: overtaking is out of scope). The full stack: lanes,
# controller and fusion, the classic sign detector with its distance calibration, behaviour.
# metrics.json judges the rules (stop_ok, red_light_ok, crosswalk_ok, highway_speed_ok,
# obstacle_ok, rules_broken); stop lines and crosswalks are placed from their signs (judge.*)
# until the road model carries them.
name: bfmc_course
seed: 1
duration_s: 95
track:
  source: generated
  seed: 1
  generator: {min_straight_m: 2.5, max_straight_m: 5.0, min_radius_m: 1.0, min_length_m: 30, max_length_m: 45}
start:
  station_m: 36.7
stack:
  signs:
    enabled: true
    backend: classic
    model: ../stack/models/signs_classic.yml.gz
    rate_hz: 10
    distance:
      file: ../stack/models/sign_distance.yml
  behaviour:
    enabled: true
props:
  # parking zone: the sign, two parked cars beside the lane
  - {kind: sign, id: 1, sign: parking, station_m: 1.0, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: box, id: 21, station_m: 1.6, offset_m: -0.62, color_rgb: [0.45, 0.45, 0.45]}
  - {kind: box, id: 22, station_m: 2.4, offset_m: -0.62, color_rgb: [0.25, 0.35, 0.25]}
  - {kind: sign, id: 2, sign: stop, station_m: 7.6, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 3, sign: crosswalk, station_m: 9.5, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: traffic_light, id: 4, light: cycle, cycle_s: [6, 6, 1], station_m: 14.8, offset_m: -0.42,
     yaw_rad: 3.14159}
  - {kind: sign, id: 5, sign: priority, station_m: 16.6, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 6, sign: highway_entrance, station_m: 22.3, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 7, sign: roundabout, station_m: 24.1, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 8, sign: one_way, station_m: 29.6, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 9, sign: highway_exit, station_m: 30.6, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 10, sign: no_entry, station_m: 31.8, offset_m: -0.42, yaw_rad: 3.14159}
  # a stopped car in the driving lane
  - {kind: box, id: 30, station_m: 33.6, offset_m: -0.185, color_rgb: [0.7, 0.1, 0.1]}
