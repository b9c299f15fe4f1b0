# how signs_yolo.onnx was made (scripts/train-signs)
model: signs_yolo.onnx
command: scripts/train-signs --data /work/s13/merged_boxes.yaml --out /work/s13/ft3/signs_yolo.onnx
  --imgsz 640x256 --roi 0.033333,0.566667 --crop 160x128 --width 10 --batch 16 --lr
  0.002 --epochs 15 --val-every 5 --seed 1 --threads 1 --small-boost 4 --init stack/models/signs_yolo.pt
  --checkpoint /work/s13/ft3/ck.pt
dataset: /work/s13
dataset_command: aurigasim dataset signs --images 4000 --seed 2027 --augment paper
  --imgsz 640 + aurigasim dataset signs --images 1000 --seed 2028 --augment none --imgsz
  640 --recipe /work/s12/ds_neg2/recipe.yaml + aurigasim dataset signs --images 800
  --seed 2030 --augment none --imgsz 640 --recipe /work/s13/ds_near/recipe.yaml +
  aurigasim dataset signs --images 1000 --seed 2031 --augment none --imgsz 640 --recipe
  /work/s13/ds_near2/recipe.yaml + aurigasim dataset signs --images 1000 --seed 2032
  --augment none --imgsz 640 --recipe /work/s13/ds_boxes/recipe.yaml
dataset_sha256: d01c6f22dd5fb035564029103af24d2808a320b8b74d177562c85a1ddf415dbb
init: /work/dev/stack/models/signs_yolo.pt
init_sha256: a9416aba4a92478b8226aecbbd3f89cb5a7f455df46a83bd005dcd04fe217391
train_images: 6240
val_images: 400
epochs: 15
imgsz:
- 640
- 256
width: 10
bins: 8
batch: 16
lr: 0.002
seed: 1
threads: 1
crop:
- 160
- 128
roi:
- 0.033333
- 0.566667
ema: 0.995
colour: 0.3
small_boost: 4.0
small_px: 16.0
parameters: 110808
wall_time_s: 768.1
resumed: 0
val_map50: 0.9506
val_map50_95: 0.7473
val_ap50_per_class:
  stop: 0.9431
  parking: 0.8974
  priority: 0.9732
  crosswalk: 0.9969
  highway_entrance: 0.9517
  highway_exit: 0.9567
  roundabout: 0.9612
  one_way: 0.9369
  no_entry: 0.9455
  traffic_light_red: 0.9872
  traffic_light_yellow: 0.9333
  traffic_light_green: 0.9238
torch: 1.13.0a0
layout: 'heads: [1, 4*bins + nc, H, W] per stride (8, 16), DFL bins then class logits'
