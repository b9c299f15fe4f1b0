# Re-runs one paper scenario and compares its metrics with the committed golden baseline.
# -DEXE=aurigasim -DSRC=source tree -DNAME=scenario name -DOUT=scratch folder -DTOL=allowed rms rise
file(REMOVE_RECURSE ${OUT})
set(golden ${SRC}/tests/golden/${NAME}.json)
if(NOT EXISTS ${golden})
  message(FATAL_ERROR "no golden baseline ${golden}: run scripts/update-golden")
endif()
execute_process(COMMAND ${EXE} run ${SRC}/scenarios/${NAME}.yaml --out ${OUT}/run --quiet
    --set outputs.plot=false --set outputs.track_png=false
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "aurigasim run ${NAME} failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${EXE} compare ${golden} ${OUT}/run --max-rms-increase ${TOL} --out ${OUT}/compare
  RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
message("${table}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NAME} regressed against ${golden} (exit ${rc}): ${err}\n"
    "If the change is intended, run scripts/update-golden and commit tests/golden/.")
endif()
