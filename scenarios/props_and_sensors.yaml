# Session 1 lost the lane here (the parked boxes beside the curve entry were taken for lane
# pixels); since session 2 (base points along the markings, the dashed-marking check, the fit
# along the lanes, the fusion's time constant) it stays in lane: RMS 0.90 cm.
# Signs and parked boxes along the road, four ToF range sensors, a noisier IMU: the seams the
# sign detector and the parking logic will use.
name: props_and_sensors
seed: 5
duration_s: 20
track:
  source: preset
  preset: oval
sim:
  sensors:
    imu:
      heading_noise_rad: 0.005
      heading_bias_rad: 0.02
props:
  - {kind: sign, id: 1, sign: parking, station_m: 2.0, offset_m: -0.45, yaw_rad: 3.14159}
  - {kind: sign, id: 2, sign: stop, station_m: 6.0, offset_m: -0.45, yaw_rad: 3.14159}
  - {kind: box, id: 10, station_m: 3.0, offset_m: -0.62, length_m: 0.45, width_m: 0.2, height_m: 0.15,
     color_rgb: [0.7, 0.1, 0.1]}
  - {kind: box, id: 11, station_m: 4.2, offset_m: -0.62, length_m: 0.45, width_m: 0.2, height_m: 0.15,
     color_rgb: [0.1, 0.3, 0.7]}
