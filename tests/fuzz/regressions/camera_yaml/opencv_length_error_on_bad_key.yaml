%YAML:1.0
---
image_width: 640
image_heigÿÿÿÿÿÿÿÿboard_width: 9
board_height: 6
square_size: 2.5000000000000001e-02
nr_of_frames: 12
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.2050000000000000e+02, 0., 3.2100000000000000e+02, 0.,
       5.1900000000000000e+02, 2.4150000000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   : cols: 5
   dt: d
   data: [ -3.0e-01, 1.0e-0i1, 1.0e-03, -1.0e-03, 0. ]
avg_reprojection_error: 3.1e-01
