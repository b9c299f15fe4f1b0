# A generated loop with the generator's tightest settings, min_radius_m 0.5 (right turns among
# its turns: the stack's weakest case, the inner marking leaves the view and the left view holds
# the road's outer edge). Since issue 17 the generator keeps the lanes driven at 1.1 x the car's
# smallest turning radius (0.552 m), so the centerline's turns are >= 0.80 m here; before, seeds
# 1-5 of these settings all had driving lanes of 0.32-0.44 m that no car can follow. 1.20 cm RMS.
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
