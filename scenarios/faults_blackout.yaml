# Sensor faults (issue 16): the camera delivers nothing for 0.5 s from t = 10 s (a loose cable).
# The lane is lost for longer than stack.failsafe.lost_timeout_s (0.5 s, plus the frame period
# and latency), so the failsafe starts slowing the car; the frames return before it stops and
# the car drives on (docs/reliability.md).
name: faults_blackout
seed: 1
duration_s: 20
track:
  source: preset
  preset: paper_fig8
stack:
  feedback: fused
  failsafe: {lost_timeout_s: 0.5, decel_mps2: 1.0}
sim:
  sensors:
    faults:
      camera:
        blackout_start_s: 10.0
        blackout_duration_s: 0.5
