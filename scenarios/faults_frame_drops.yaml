# Sensor faults (issue 16): the paper's full system on paper_fig8 while 20 % of the camera
# frames are lost at random, and bursts of 3 lost frames start at 2 % of the frames. The fusion
# propagates the lane errors with the IMU and encoder between the frames that arrive.
name: faults_frame_drops
seed: 1
duration_s: 50
track:
  source: preset
  preset: paper_fig8
stack:
  feedback: fused
sim:
  sensors:
    faults:
      camera:
        drop_probability: 0.2
        burst_probability: 0.02
        burst_frames: 3
