# A generated loop with turns down to 0.5 m centreline radius, right turns among them (the stack's
# weakest case: the inner marking leaves the view and the left view holds the road's outer edge).
# Stays in lane with the default stack (1.4 cm RMS); other seeds of the same generator leave the
# lane once for a moment in a right turn (--set track.seed=2 or 6, see docs/results.md).
name: tight_turns
seed: 7
duration_s: 30
track:
  source: generated
  seed: 5
  generator:
    min_radius_m: 0.5
    max_radius_m: 1.0
    min_length_m: 14
    max_length_m: 24
