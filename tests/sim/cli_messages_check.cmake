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
