# how stage 1 of signs_yolo.onnx was made (scripts/train-signs; stage 2 in signs_yolo.train.yaml fine-tuned its weights, init_sha256 there)
model: signs_yolo.onnx
command: scripts/train-signs --data /work/s12/merged --out /work/s12/m2/signs_yolo.onnx
  --imgsz 640x256 --roi 0.033333,0.566667 --crop 160x128 --width 10 --batch 16 --lr
  0.004 --epochs 120 --val-every 10 --seed 1 --threads 1 --small-boost 4 --checkpoint
  /work/s12/m2/ck.pt --resume
dataset: /work/s12/merged
dataset_command: aurigasim dataset signs --images 4000 --seed 2027 --augment paper
  --imgsz 640 + aurigasim dataset signs --images 1000 --seed 2028 --augment none --imgsz
  640 --recipe /work/s12/ds_neg2/recipe.yaml
dataset_sha256: 35c615808d70e00efd4b627ae7a8caee95292fe49befcff3f18bb3080d2c9e6c
init: null
init_sha256: null
train_images: 4000
val_images: 400
epochs: 120
imgsz:
- 640
- 256
width: 10
bins: 8
batch: 16
lr: 0.004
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
wall_time_s: 4809.7
resumed: 0
val_map50: 0.9518
val_map50_95: 0.7442
val_ap50_per_class:
  stop: 0.9504
  parking: 0.9014
  priority: 0.9726
  crosswalk: 0.9798
  highway_entrance: 0.9319
  highway_exit: 0.9886
  roundabout: 0.9419
  one_way: 0.9435
  no_entry: 0.9396
  traffic_light_red: 0.9851
  traffic_light_yellow: 0.9498
  traffic_light_green: 0.937
torch: 1.13.0a0
layout: 'heads: [1, 4*bins + nc, H, W] per stride (8, 16), DFL bins then class logits'
