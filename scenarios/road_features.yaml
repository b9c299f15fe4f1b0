# Road features on the paper_fig8 course (docs/tracks.md, "Road features"): a BFMC parallel
# parking zone with three parked cars and its sign on the first straight (stations 0 .. 8.33 m),
# a stop line with its sign, a crosswalk and a highway section on the second (12.5 .. 20.83 m).
# Lane keeping only: the car drives past them.
#   aurigasim run scenarios/road_features.yaml   -> out/road_features/track.png, road.yaml, features.yaml
name: road_features
seed: 1
duration_s: 30
track:
  source: preset
  preset: paper_fig8
  features:
    parking:
      - station_m: 3.0
        bay_count: 4
        cars:
          - {bay: 0}
          - {bay: 2, offset_long_m: 0.08, offset_lat_m: -0.02, yaw_deg: 4}
          - {bay: 3, offset_long_m: -0.05}
    stop_lines:
      - station_m: 7.6
    crosswalks:
      - station_m: 13.6
    highway:
      - {station_m: 15.5, length_m: 4.5}
start:
  station_m: 0.5
stack:
  cruise_speed_mps: 0.5
  feedback: fused
  controller:
    distance_only: false
