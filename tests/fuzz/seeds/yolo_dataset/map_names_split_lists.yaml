# names as an {id: name} map, splits as lists, a missing test split
path: .
train: [images/train, images/val]
val:
  - images/val
test:
names:
  0: stop
  1: parking
#labels
1 0.25 0.75 0.5 0.5
