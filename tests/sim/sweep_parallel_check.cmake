# scripts/sweep-parallel (GNU parallel, 2 shards, merged) gives the results.csv of a one-machine sweep.
# -DEXE=aurigasim -DSRC=source tree -DOUT=scratch folder
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(WRITE ${OUT}/small.yaml "name: small_list
base: ${SRC}/scenarios/paper_fig8_full.yaml
set: [\"duration_s=1.0\", \"camera.width_px=320\", \"camera.height_px=240\", \"outputs.plot=false\", \"outputs.track_png=false\"]
vary:
  - {key: stack.controller.k_distance, values: [\"2.0\", \"3.0\", \"4.0\"]}
  - {key: stack.controller.k_angle, values: [\"0.6\", \"1.2\"]}
")
execute_process(COMMAND ${EXE} sweep ${OUT}/small.yaml --jobs 2 --out ${OUT}/single
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "single sweep failed (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${SRC}/scripts/sweep-parallel ${OUT}/small.yaml --out ${OUT}/par --shards 2 --jobs 1
    --aurigasim ${EXE}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "scripts/sweep-parallel failed (${rc}): ${out} ${err}")
endif()
file(READ ${OUT}/single/results.csv single)
file(READ ${OUT}/par/results.csv merged)
if(NOT single STREQUAL merged)
  message(FATAL_ERROR "merged shards differ from the single sweep:\n${single}\nvs\n${merged}")
endif()
string(REGEX MATCHALL ",ok," oks "${merged}")
list(LENGTH oks n)
if(NOT n EQUAL 6)
  message(FATAL_ERROR "expected 6 ok runs, got ${n}:\n${merged}")
endif()
