# The paper's final system (Fig. 8-B): distance, integral and heading terms, the heading fused
# from vision (30 Hz) and the IMU (100 Hz), on the paper_fig8 course for 50 s at 0.5 m/s.
name: paper_fig8_full
seed: 1
duration_s: 50
track:
  source: preset
  preset: paper_fig8
start:
  station_m: 0.0
stack:
  cruise_speed_mps: 0.5
  feedback: fused
  controller:
    distance_only: false
