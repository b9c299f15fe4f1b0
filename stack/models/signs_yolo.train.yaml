# how signs_yolo.onnx was made (scripts/train-signs); written to /tmp/yolo_final and copied here.
# dataset_command was added by hand from the run (train-signs records it since).
model: signs_yolo.onnx
command: scripts/train-signs --data out/signs_ds --out /tmp/yolo_final/signs_yolo.onnx
  --epochs 24 --width 12 --crop half --batch 16 --lr 0.004 --seed 1
dataset: out/signs_ds
dataset_command: aurigasim dataset signs --out out/signs_ds --images 1000 --seed 13 --augment paper --jobs 2
dataset_sha256: 0ea7540cbaa0867a54eb0ef9e445ab8c5317c4781b9ab20a548ea6c58cea20e3
train_images: 800
val_images: 100
epochs: 24
imgsz:
- 320
- 256
width: 12
bins: 8
batch: 16
lr: 0.004
seed: 1
threads: 1
crop:
- 160
- 128
parameters: 158572
wall_time_s: 854.1
val_map50: 0.3739
val_map50_95: 0.2336
val_ap50_per_class:
  stop: 0.5708
  parking: 0.0379
  priority: 0.5586
  crosswalk: 0.2783
  highway_entrance: 0.246
  highway_exit: 0.6053
  roundabout: 0.2276
  one_way: 0.3318
  no_entry: 0.103
  traffic_light_red: 0.5626
  traffic_light_yellow: 0.5356
  traffic_light_green: 0.4296
torch: 1.13.0a0
layout: 'heads: [1, 4*bins + nc, H, W] per stride (8, 16), DFL bins then class logits'
