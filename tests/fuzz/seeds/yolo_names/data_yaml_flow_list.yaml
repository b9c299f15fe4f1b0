# an Ultralytics data.yaml: names as a flow list, nc checked
path: ../datasets/bfmc
train: images/train
val: images/val
nc: 3
names: ['stop', "parking", priority]  # quoted and plain
