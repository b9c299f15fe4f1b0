# Fuzz targets (issue 16). With AURIGA_FUZZ=ON (clang; the `fuzz` preset builds the whole tree
# with ASan + UBSan and libFuzzer's coverage) each target is a libFuzzer binary run by
# scripts/fuzz. Without it each target is linked to replay_main.cpp and replays its saved
# regression inputs (tests/fuzz/regressions/<target>/) in the normal test run.
# The sign detectors' inputs (sign_classic_model, yolo_names, sign_distance) and the YOLO
# dataset reader (yolo_dataset) joined in session 5; the detectors on arbitrary images (sign_images,
# both backends with the shipped models) in session 9.
set(AURIGA_FUZZ_TARGETS scenario road sweep camera_yaml lanes sign_classic_model yolo_names sign_distance yolo_dataset sign_images)
set(fuzz_libs_scenario auriga::sim)
set(fuzz_libs_road auriga::tracks)
set(fuzz_libs_sweep auriga::sim)
set(fuzz_libs_camera_yaml auriga::stack)
set(fuzz_libs_lanes auriga::stack)
set(fuzz_libs_sign_classic_model auriga::stack)
set(fuzz_libs_yolo_names auriga::stack)
set(fuzz_libs_sign_distance auriga::stack)
set(fuzz_libs_sign_images auriga::stack)
# the dataset reader's own source with what it needs (sim/include, yaml-cpp, the duplicate-key
# check), not the whole simulator: the sanitizer build of this target takes a minute, not half an hour
set(fuzz_libs_yolo_dataset auriga::sim_archive auriga::yaml_duplicate_keys yaml-cpp)
set(fuzz_sources_yolo_dataset ${PROJECT_SOURCE_DIR}/sim/src/signs/yolo_dataset.cpp)

foreach(t IN LISTS AURIGA_FUZZ_TARGETS)
  if(AURIGA_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp ${fuzz_sources_${t}})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} fuzz_${t}.cpp replay_main.cpp ${fuzz_sources_${t}})
  endif()
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(t STREQUAL "yolo_names")
    # the names parser is the stack's internal (detail) API of the yolo_onnx backend
    target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR}/stack/src)
  endif()
  if(t STREQUAL "sign_images")
    # the shipped models, read from the source tree
    target_compile_definitions(fuzz_${t} PRIVATE AURIGA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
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
