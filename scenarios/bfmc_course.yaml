# One generated BFMC-style lap with every decision of the behaviour layer (docs/stack.md,
# "Behaviour"): a BFMC parking zone (track.features: bays, parked cars, its sign; the stack
# parks in the 0.78 m gap, waits and leaves), a painted stop line with its stop sign
# (stand >= 3 s at the line, seen in the bird's-eye view), a zebra crosswalk with its sign and a
# pedestrian doll on it (slow through the zone, yield to the doll), a cycling traffic light, priority / roundabout /
# one-way / no-entry signs (recorded), a painted highway section (0.37 m lanes) with its entrance
# and exit signs (cruise 0.7 m/s) and a stopped car in the lane at the end (stop and wait: overtaking is out of
# scope). The full stack: lanes, controller and fusion, the classic sign detector with its
# distance calibration, behaviour, parking.
# metrics.json judges the rules (stop_ok, red_light_ok, crosswalk_ok, highway_speed_ok,
# obstacle_ok, parked, rules_broken) against the truth: the stop line, crosswalk, highway section
# and parking zone are road features (track.features, with their signs 0.30 m before them); the
# highway speed is judged on the painted section, parked in its bays; crosswalk_ok also needs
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
    # straight 23.0-28.2 to straight 33.7-37.5 over the curve: the BFMC highway layout (0.37 m
    # lanes, 4 cm lines, 9/9 cm dashes) from 24.9 to 35.5; its entrance sign 0.30 m before the
    # start (24.6), its exit sign 0.30 m before the end (35.2)
    highway:
      - {station_m: 24.9, length_m: 10.6}
    # straight 38.7-43.8: four BFMC bays from 40.5 (the parking sign at 40.2); cars the robot's
    # size in bays 0, 1 (0.13 m forward) and 3 (0.26 m back): a 0.515 m gap the car skips, then
    # the 0.78 m one it parks in (as scenarios/parking.yaml)
    parking:
      - station_m: 40.5
        bay_count: 4
        cars:
          - {bay: 0, color_rgb: [0.45, 0.45, 0.45]}
          - {bay: 1, offset_long_m: 0.13, color_rgb: [0.25, 0.35, 0.25]}
          - {bay: 3, offset_long_m: -0.26, color_rgb: [0.45, 0.45, 0.45]}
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
  # straight 15.5-20.7: traffic light, priority
  - {kind: traffic_light, id: 4, light: cycle, cycle_s: [6, 6, 1], station_m: 17.6, offset_m: -0.42,
     yaw_rad: 3.14159}
  - {kind: sign, id: 5, sign: priority, station_m: 20.2, offset_m: -0.42, yaw_rad: 3.14159}
  # on the highway (its road edge at -0.43 m): roundabout
  - {kind: sign, id: 7, sign: roundabout, station_m: 26.6, offset_m: -0.49, yaw_rad: 3.14159}
  # straight 33.7-37.5 after the highway: one-way, no-entry, a stopped car in the lane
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
