path: /nonexistent/datasets/bfmc
train: images/train
names: {0: a}
#labels
0 0.5 0.5 1e-3 1e-3
