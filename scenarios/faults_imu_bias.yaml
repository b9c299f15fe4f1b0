# Sensor faults (issue 16): from t = 5 s the IMU's yaw rate reads 0.05 rad/s (2.9 deg/s) too
# high, so its integrated heading runs off by 0.05 rad every second. The fusion's vision
# correction absorbs it: the heading estimate stays within the bound of docs/reliability.md.
name: faults_imu_bias
seed: 1
duration_s: 30
track:
  source: preset
  preset: paper_fig8
stack:
  feedback: fused
sim:
  sensors:
    faults:
      imu:
        bias_start_s: 5.0
        yaw_rate_bias_radps: 0.05
