# class names of signs_yolo.onnx (Ultralytics names format)
names:
  0: stop
  1: parking
  2: priority
  3: crosswalk
  4: highway_entrance
  5: highway_exit
  6: roundabout
  7: one_way
  8: no_entry
  9: traffic_light_red
  10: traffic_light_yellow
  11: traffic_light_green
