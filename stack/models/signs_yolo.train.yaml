# how signs_yolo.onnx was made (scripts/train-signs)
model: signs_yolo.onnx
command: scripts/train-signs --data out/sign-models/yolo_dataset --out out/yolo_long/signs_yolo.onnx
  --imgsz 480x192 --roi 0.033333,0.566667 --crop 160x96 --width 12 --batch 16 --lr
  0.004 --epochs 12 --val-every 4 --seed 1 --threads 1
dataset: /work/wt/yolo/out/sign-models/yolo_dataset
dataset_command: aurigasim dataset signs --images 4000 --seed 2027 --augment paper
  --imgsz 640
dataset_sha256: 32a639ceebfc78a8d3f9adf8af391d62a761794903267f43ecdfeea1a3b58679
train_images: 3200
val_images: 400
epochs: 12
imgsz:
- 480
- 192
width: 12
bins: 8
batch: 16
lr: 0.004
seed: 1
threads: 1
crop:
- 160
- 96
roi:
- 0.033333
- 0.566667
ema: 0.995
colour: 0.3
parameters: 158572
wall_time_s: 2729.5
val_map50: 0.5843
val_map50_95: 0.3972
val_ap50_per_class:
  stop: 0.4989
  parking: 0.4346
  priority: 0.7811
  crosswalk: 0.754
  highway_entrance: 0.525
  highway_exit: 0.4826
  roundabout: 0.6316
  one_way: 0.1038
  no_entry: 0.359
  traffic_light_red: 0.7233
  traffic_light_yellow: 0.8458
  traffic_light_green: 0.8715
torch: 1.13.0a0
layout: 'heads: [1, 4*bins + nc, H, W] per stride (8, 16), DFL bins then class logits'
