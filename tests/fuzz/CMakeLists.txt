# Fuzz targets (issue 16). With AURIGA_FUZZ=ON (clang; the `fuzz` preset builds the whole tree
# with ASan + UBSan and libFuzzer's coverage) each target is a libFuzzer binary run by
# scripts/fuzz. Without it each target is linked to replay_main.cpp and replays its saved
# regression inputs (tests/fuzz/regressions/<target>/) in the normal test run.
set(AURIGA_FUZZ_TARGETS scenario road sweep camera_yaml lanes)
set(fuzz_libs_scenario auriga::sim)
set(fuzz_libs_road auriga::tracks)
set(fuzz_libs_sweep auriga::sim)
set(fuzz_libs_camera_yaml auriga::stack)
set(fuzz_libs_lanes auriga::stack)

foreach(t IN LISTS AURIGA_FUZZ_TARGETS)
  if(AURIGA_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} fuzz_${t}.cpp replay_main.cpp)
  endif()
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${t} PRIVATE ${fuzz_libs_${t}} auriga::options)
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  if(AURIGA_FUZZ)
    # -runs=0: run each input of the folder once, no fuzzing (a folder alone would be a corpus)
    add_test(NAME fuzz_regressions_${t} COMMAND fuzz_${t} -runs=0 ${dir})
  else()
    add_test(NAME fuzz_regressions_${t} COMMAND fuzz_${t} ${dir})
  endif()
  set_tests_properties(fuzz_regressions_${t} PROPERTIES LABELS "fuzz" WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
