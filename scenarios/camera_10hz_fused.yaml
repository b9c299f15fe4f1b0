# A slow camera (10 Hz, 80 ms latency) with the IMU fusion: stays in lane.
name: camera_10hz_fused
seed: 2
duration_s: 30
track: {source: preset, preset: paper_fig8}
sim:
  sensors:
    camera: {rate_hz: 10, latency_s: 0.08}
stack:
  feedback: fused
