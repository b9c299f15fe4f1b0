names: [a, b]
#labels
0 0.5 0.5 0.2 0.2 extra
