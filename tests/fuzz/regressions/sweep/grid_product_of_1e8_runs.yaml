base: a.yaml
vary:
  - {key: a, from: 0, to: 1, count: 10000}
  - {key: b, from: 0, to: 1, count: 10000}
