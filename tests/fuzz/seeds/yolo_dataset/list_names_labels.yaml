path: .
train: images/train
val: images/val
nc: 3
names: [stop, parking, priority]
#labels
0 0.5 0.5 0.25 0.25
2 0.1 0.9 0.05 0.1

1 0.999 0.001 1 1
