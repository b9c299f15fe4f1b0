# The lamp-coloured near-doll dataset of stack/models/signs_yolo.onnx (scripts/make-yolo-model,
# fine-tuning stage): as signs_yolo.near_dolls.yaml, a near doll in 80 % of the frames, and half
# the dolls in a shirt of a lamp's colour (red, the closed loop's default amber, green).
rendered:
  images_per_world: 20
  generated_track_fraction: 0.7
  props_per_world: 14
  light_fraction: 0.5
  min_spacing_m: 0.7
  distance_m: [0.2, 2.5]
  face_height_m: [0.18, 0.22]
  edge_offset_m: [0.04, 0.12]
  sign_yaw_jitter_deg: 12.0
  lateral_jitter_m: 0.07
  heading_jitter_deg: 10.0
  light_azimuth_jitter_deg: 45.0
  exposure_gain: [0.85, 1.15]
  obstacle_p: 0.3
  turned_away_p: 0.5
  pedestrians_per_world: 6
  lamp_coloured_shirt_p: 0.5
  near_pedestrian_p: 0.8
  lightings: []
augment:
  fraction: 0.5
  objects: [1, 4]
  size_px: [14.0, 150.0]
  photo_background_p: 0.5
  flip_p: 0.5
  rotation_deg: 15.0
  shear_deg: 10.0
  brightness: 40.0
  contrast: [0.7, 1.3]
  saturation: [0.6, 1.4]
  hue_deg: 8.0
  noise_p: 0.5
  noise_sigma: [2.0, 12.0]
  erase_p: 0.3
  erase_area: [0.05, 0.3]
  erase_noise_sigma: 20.0
labels:
  min_box_px: 8
  min_visible_fraction: 0.35
