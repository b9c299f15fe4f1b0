# Known to fail today: under dim light on this loop the lane estimate is lost in a curve
# and the failsafe stops the car (see the notes of the closed-loop issue).
# A procedurally generated BFMC-style loop under dim light.
name: generated_dim
seed: 7
duration_s: 30
track:
  source: generated
  seed: 42
  generator:
    min_radius_m: 0.8
    min_length_m: 14
    max_length_m: 24
lighting:
  preset: dim
