# how signs_yolo.onnx was made (scripts/train-signs)
model: signs_yolo.onnx
command: scripts/train-signs --data /work/lead/yolo/yolo_dataset --out /work/lead/s11/r3/signs_yolo.onnx
  --imgsz 640x256 --roi 0.033333,0.566667 --crop 160x128 --width 10 --batch 16 --lr
  0.004 --epochs 150 --val-every 10 --seed 1 --threads 1 --small-boost 4 --checkpoint
  /work/lead/s11/r3/ck.pt --resume
dataset: /work/lead/yolo/yolo_dataset
dataset_command: aurigasim dataset signs --images 4000 --seed 2027 --augment paper
  --imgsz 640
dataset_sha256: ef94b53d519831df71732a7250aad3866d57dd934754d410df4bdc6a2a42dff6
train_images: 3200
val_images: 400
epochs: 150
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
wall_time_s: 3673.1
resumed: 0
val_map50: 0.9525
val_map50_95: 0.7581
val_ap50_per_class:
  stop: 0.9875
  parking: 0.9129
  priority: 0.9816
  crosswalk: 0.9965
  highway_entrance: 0.9519
  highway_exit: 0.8947
  roundabout: 0.9425
  one_way: 0.9476
  no_entry: 0.9459
  traffic_light_red: 0.9636
  traffic_light_yellow: 0.9333
  traffic_light_green: 0.9721
torch: 1.13.0a0
layout: 'heads: [1, 4*bins + nc, H, W] per stride (8, 16), DFL bins then class logits'
