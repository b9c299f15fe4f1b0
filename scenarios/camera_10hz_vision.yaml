# The same slow camera with vision alone (values held between frames).
name: camera_10hz_vision
seed: 2
duration_s: 30
track: {source: preset, preset: paper_fig8}
sim:
  sensors:
    camera: {rate_hz: 10, latency_s: 0.08}
stack:
  feedback: vision
