base: a.yaml
repeats: 2
repeats: 3
