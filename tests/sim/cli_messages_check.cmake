# What a newcomer sees on the terminal (issue 19): errors name their cause, OpenCV's own warnings
# stay hidden, and `render --labels` writes the viewable colour label image beside the raw one.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})

# a typo in an override's key path is the override's, not the scenario file's
execute_process(COMMAND ${EXE} run ${SRC}/scenarios/quickstart.yaml --out ${OUT}/typo --set stack.controler.k_angle=1
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "^aurigasim: --set stack.controler.k_angle=1: stack.controler: unknown key")
  message(FATAL_ERROR "an override's typo must name the --set (exit 2): ${rc} ${err}")
endif()
if(err MATCHES "quickstart.yaml")
  message(FATAL_ERROR "the scenario file is blamed for the override's typo: ${err}")
endif()

# an unreadable sign artwork: the project's message alone, no OpenCV warning before it
execute_process(COMMAND ${EXE} render --preset oval --station 1 --signs 1 --sign-dir ${OUT}/no_such_dir
  --out ${OUT}/bad.png RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "no_such_dir/stop.png': cannot read the image")
  message(FATAL_ERROR "a missing sign artwork must be named (exit 2): ${rc} ${err}")
endif()
if(err MATCHES "WARN")
  message(FATAL_ERROR "OpenCV's own warning leaked: ${err}")
endif()
# --verbose lets OpenCV speak again
execute_process(COMMAND ${EXE} --verbose render --preset oval --station 1 --signs 1 --sign-dir ${OUT}/no_such_dir
  --out ${OUT}/bad.png RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "WARN")
  message(FATAL_ERROR "--verbose should show OpenCV's warning: ${rc} ${err}")
endif()

# --labels: the raw ids, their colour version and the truth picture
execute_process(COMMAND ${EXE} render --preset oval --station 3 --labels --width 320 --height 240
  --out ${OUT}/frame.png RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "render --labels failed: ${rc} ${out} ${err}")
endif()
foreach(f frame_labels.png frame_labels_colour.png frame_truth.png)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "render --labels did not write ${f}: ${out}")
  endif()
endforeach()
file(SIZE ${OUT}/frame_labels.png raw)
file(SIZE ${OUT}/frame_labels_colour.png colour)
if(NOT colour GREATER raw)
  message(FATAL_ERROR "the colour label image (${colour} bytes) should hold more than the raw ids (${raw} bytes)")
endif()

# bad actor input: a pedestrian schedule that does not increase, an obstacle off the track (exit 2,
# file:line:column and the key)
file(WRITE ${OUT}/bad_schedule.yaml "name: bad\nactors:\n  pedestrians:\n    - id: 5\n      station_m: 2\n      schedule_s: [1.0, 9.0, 8.0]\n")
execute_process(COMMAND ${EXE} run ${OUT}/bad_schedule.yaml --out ${OUT}/bad_schedule
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "bad_schedule.yaml:6:30: actors.pedestrians\\[0\\].schedule_s\\[2\\]: departure times must increase")
  message(FATAL_ERROR "a schedule that does not increase must be named (exit 2): ${rc} ${err}")
endif()
file(WRITE ${OUT}/off_track.yaml "name: bad\nactors:\n  obstacles:\n    - {id: 3, station_m: 40.0}\n")
execute_process(COMMAND ${EXE} run ${OUT}/off_track.yaml --out ${OUT}/off_track
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "off_track.yaml:4:26: actors.obstacles\\[0\\].station_m: off the track")
  message(FATAL_ERROR "an obstacle off the track must be named (exit 2): ${rc} ${err}")
endif()

# a user's own photos (issue 17): render writes the camera YAML its frame implies, lanes reads it,
# and a point pair inside the masked rows (the bonnet) is warned about, naming the point and row
execute_process(COMMAND ${EXE} render --preset oval --station 0.3 --out ${OUT}/own.png --camera-yaml ${OUT}/own_camera.yaml
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${OUT}/own_camera.yaml OR NOT out MATCHES "fx 530.47")
  message(FATAL_ERROR "render --camera-yaml failed: ${rc} ${out} ${err}")
endif()
execute_process(COMMAND ${EXE} lanes ${OUT}/own.png --camera ${OUT}/own_camera.yaml
  --birdseye "510.3,323.2,128.7,323.2,410.7,205.3,228.3,205.3;0.45,-0.175,0.45,0.175,1.0,-0.175,1.0,0.175"
  --ignore-rows-from 0.6 --no-images --out ${OUT}/own_lanes RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err MATCHES "--birdseye point 1 \\(510.3, 323.2\\) lies in the ignored rows \\(from row 288\\)")
  message(FATAL_ERROR "a point pair under the mask must be warned about: ${rc} ${err}")
endif()
file(READ ${OUT}/own_lanes/estimates.csv est)
if(NOT est MATCHES "both_lanes")
  message(FATAL_ERROR "the rendered frame's two lanes were not found through its own camera YAML: ${est}")
endif()
