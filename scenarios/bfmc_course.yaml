# One generated BFMC-style lap with every decision of the behaviour layer (docs/stack.md,
# "Behaviour"), each on a straight of the loop: a parking sign with parked cars in BFMC bays
# (the stack parks in the 0.78 m gap, waits and leaves), a painted stop line with its stop sign
# (stand >= 3 s at the line, seen in the bird's-eye view), a zebra crosswalk with its sign and a
# pedestrian doll on it (slow through the zone, yield to the doll), a cycling traffic light, priority / roundabout /
# one-way / no-entry signs (recorded), a highway stretch between an entrance and an exit sign
# (cruise 0.7 m/s) and a stopped car in the lane at the end (stop and wait: overtaking is out of
# scope). The full stack: lanes, controller and fusion, the classic sign detector with its
# distance calibration, behaviour, parking.
# metrics.json judges the rules (stop_ok, red_light_ok, crosswalk_ok, highway_speed_ok,
# obstacle_ok, parked, rules_broken) against the truth: the painted stop line and crosswalk are
# road features (track.features, with their signs 0.30 m before them); crosswalk_ok also needs
# that the car does not enter the stripes while the doll is on the road and never touches it.
name: bfmc_course
seed: 1
duration_s: 130
track:
  source: generated
  seed: 4
  generator: {min_straight_m: 3.5, max_straight_m: 6.0, min_radius_m: 1.0, min_length_m: 40, max_length_m: 55}
  features:
    # straight 4.2-9.3: a stop line (its sign at 6.2), a crosswalk (its sign at 8.6)
    stop_lines:
      - {station_m: 6.5}
    crosswalks:
      - {station_m: 8.9}
start:
  station_m: 38.8
sim:
  sensors:
    # the AurigaBot's four VL53L1X-like sensors (the defaults), listed so that sweeps can vary them
    range:
      - {name: front, x_m: 0.33, y_m: 0.0, yaw_rad: 0.0}
      - {name: rear, x_m: -0.07, y_m: 0.0, yaw_rad: 3.14159265}
      - {name: left, x_m: 0.13, y_m: 0.095, yaw_rad: 1.57079633}
      - {name: right, x_m: 0.13, y_m: -0.095, yaw_rad: -1.57079633}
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
    stop_line_from_sign_m: 0.30   # the stop line's sign stands 0.30 m before it (track.features)
  parking:
    enabled: true
props:
  # parking zone (straight 38.7-43.8): the sign, three cars the robot's size in the bays
  - {kind: sign, id: 1, sign: parking, station_m: 40.2, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: box, id: 11, station_m: 40.7825, offset_m: -0.555, length_m: 0.40, width_m: 0.19, height_m: 0.12,
     color_rgb: [0.45, 0.45, 0.45]}
  - {kind: box, id: 12, station_m: 41.6975, offset_m: -0.555, length_m: 0.40, width_m: 0.19, height_m: 0.12,
     color_rgb: [0.25, 0.35, 0.25]}
  - {kind: box, id: 13, station_m: 42.8775, offset_m: -0.555, length_m: 0.40, width_m: 0.19, height_m: 0.12,
     color_rgb: [0.45, 0.45, 0.45]}
  # straight 15.5-20.7: traffic light, priority
  - {kind: traffic_light, id: 4, light: cycle, cycle_s: [6, 6, 1], station_m: 17.6, offset_m: -0.42,
     yaw_rad: 3.14159}
  - {kind: sign, id: 5, sign: priority, station_m: 20.2, offset_m: -0.42, yaw_rad: 3.14159}
  # straight 23.0-28.2: highway entrance, roundabout
  - {kind: sign, id: 6, sign: highway_entrance, station_m: 24.6, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 7, sign: roundabout, station_m: 26.6, offset_m: -0.42, yaw_rad: 3.14159}
  # straight 33.7-37.5: highway exit, one-way, no-entry, a stopped car in the lane
  - {kind: sign, id: 8, sign: highway_exit, station_m: 35.2, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 9, sign: one_way, station_m: 36.0, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: sign, id: 10, sign: no_entry, station_m: 36.7, offset_m: -0.42, yaw_rad: 3.14159}
  - {kind: box, id: 30, station_m: 37.5, offset_m: -0.185, color_rgb: [0.7, 0.1, 0.1]}
actors:
  pedestrians:
    # BFMC's doll on the crosswalk (its centre line, station 9.075): it steps from the right
    # kerb into the middle of the driving lane at 55 s, stands there while the car comes (the car
    # reaches the crosswalk at about 58 s) and walks back to the kerb at 61 s. The stack senses it
    # with the front ToF only, so the doll stands in the driving lane: a pedestrian in the other
    # lane is out of the ToF's view (no camera detector of people).
    - id: 40
      station_m: 9.075
      from_offset_m: -0.55
      to_offset_m: -0.185
      schedule_s: [55.0, 61.0]
