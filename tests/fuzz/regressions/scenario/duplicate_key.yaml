name: a
duration_s: 3
name: b
