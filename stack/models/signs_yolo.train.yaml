# how signs_yolo.onnx was made (scripts/train-signs)
model: signs_yolo.onnx
command: scripts/train-signs --data /work/lead/yolo/yolo_dataset --out /work/lead/yolo/run640w10c128/signs_yolo.onnx
  --imgsz 640x256 --roi 0.033333,0.566667 --crop 160x128 --width 10 --batch 16 --lr
  0.004 --epochs 100 --val-every 10 --seed 1 --threads 1 --checkpoint /work/lead/yolo/run640w10c128/ck.pt
  --resume
dataset: /work/lead/yolo/yolo_dataset
dataset_command: aurigasim dataset signs --images 4000 --seed 2027 --augment paper
  --imgsz 640
dataset_sha256: ef94b53d519831df71732a7250aad3866d57dd934754d410df4bdc6a2a42dff6
train_images: 3200
val_images: 400
epochs: 100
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
parameters: 110808
wall_time_s: 7642.7
resumed: 0
val_map50: 0.9249
val_map50_95: 0.7248
val_ap50_per_class:
  stop: 0.9357
  parking: 0.8998
  priority: 0.928
  crosswalk: 0.9545
  highway_entrance: 0.9478
  highway_exit: 0.95
  roundabout: 0.9056
  one_way: 0.9408
  no_entry: 0.8269
  traffic_light_red: 0.9583
  traffic_light_yellow: 0.9147
  traffic_light_green: 0.9373
torch: 1.13.0a0
layout: 'heads: [1, 4*bins + nc, H, W] per stride (8, 16), DFL bins then class logits'
