# tests of sim/: one auriga_add_test per suite
auriga_add_test(archive_test SOURCES archive_test.cpp LIBS auriga::sim_archive LABELS sim)
auriga_add_test(recorder_test SOURCES recorder_test.cpp LIBS auriga::sim_report LABELS sim)
# vehicle physics, actuators, sensors, scheduler and ground truth (issue 3)
auriga_add_test(vehicle_test SOURCES vehicle_test.cpp LIBS auriga::sim LABELS sim)
auriga_add_test(scenario_test SOURCES scenario_test.cpp LIBS auriga::sim LABELS sim)
# traffic rules of a run (issue 15)
auriga_add_test(rules_test SOURCES rules_test.cpp LIBS auriga::sim LABELS sim)
auriga_add_test(behaviour_test SOURCES behaviour_test.cpp LIBS auriga::sim LABELS sim closed_loop signs)
auriga_add_test(road_features_test SOURCES road_features_test.cpp LIBS auriga::sim LABELS sim)
auriga_add_test(scheduler_test SOURCES scheduler_test.cpp LIBS auriga::sim LABELS sim)
auriga_add_test(actuators_test SOURCES actuators_test.cpp LIBS auriga::sim LABELS sim)
auriga_add_test(sensors_test SOURCES sensors_test.cpp LIBS auriga::sim LABELS sim)
auriga_add_test(vehicle_sim_test SOURCES vehicle_sim_test.cpp LIBS auriga::sim LABELS sim)
# contacts counted with contact impulses, kinematic actors (issues 14, 15)
auriga_add_test(world_test SOURCES world_test.cpp LIBS auriga::sim LABELS sim)
auriga_add_test(actors_test SOURCES actors_test.cpp LIBS auriga::sim opencv_imgcodecs LABELS sim closed_loop)
auriga_add_test(runner_test SOURCES runner_test.cpp LIBS auriga::sim LABELS sim closed_loop)
auriga_add_test(config_fields_test SOURCES config_fields_test.cpp LIBS auriga::sim LABELS sim)
# closed loop on every shipped lane layout (issue 17)
auriga_add_test(layouts_test SOURCES layouts_test.cpp LIBS auriga::sim LABELS sim closed_loop)
# the truth pictures for people: colour labels and legends (issue 19)
auriga_add_test(truth_pictures_test SOURCES truth_pictures_test.cpp LIBS auriga::sim LABELS sim)
# the lane accuracy harness (issue 5)
auriga_add_test(eval_lanes_test SOURCES eval_lanes_test.cpp LIBS auriga::sim LABELS sim)
add_test(NAME aurigasim_eval_lanes_writes_results
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:aurigasim> -DOUT=${CMAKE_BINARY_DIR}/test-eval-lanes
    -P ${CMAKE_CURRENT_SOURCE_DIR}/eval_lanes_check.cmake)
set_tests_properties(aurigasim_eval_lanes_writes_results PROPERTIES LABELS sim ENVIRONMENT CI=1)
auriga_add_benchmark(bench_sim SOURCES bench_sim.cpp LIBS auriga::sim)
# the traffic-sign dataset generator (issue 12); the CLI test spawns aurigasim
auriga_add_test(dataset_signs_test SOURCES dataset_signs_test.cpp LIBS auriga::sim opencv_imgcodecs opencv_imgproc LABELS sim signs)
target_compile_definitions(dataset_signs_test PRIVATE AURIGASIM_EXE="$<TARGET_FILE:aurigasim>")
add_dependencies(dataset_signs_test aurigasim)
auriga_add_benchmark(bench_dataset SOURCES bench_dataset.cpp LIBS auriga::sim)
add_test(NAME aurigasim_drive_writes_trajectory
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:aurigasim> -DOUT=${CMAKE_BINARY_DIR}/test-drive
    -P ${CMAKE_CURRENT_SOURCE_DIR}/drive_check.cmake)
set_tests_properties(aurigasim_drive_writes_trajectory PROPERTIES LABELS sim)
add_test(NAME aurigasim_messages_name_the_cause
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:aurigasim> -DSRC=${PROJECT_SOURCE_DIR}
    -DOUT=${CMAKE_BINARY_DIR}/test-cli-messages -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_messages_check.cmake)
set_tests_properties(aurigasim_messages_name_the_cause PROPERTIES LABELS sim)
# sweeps, shards, merge and regression comparison (issue 7); the CLI tests spawn aurigasim
auriga_add_test(sweep_test SOURCES sweep_test.cpp LIBS auriga::sim LABELS sim sweep)
target_compile_definitions(sweep_test PRIVATE AURIGASIM_EXE="$<TARGET_FILE:aurigasim>")
add_dependencies(sweep_test aurigasim)
auriga_add_test(compare_test SOURCES compare_test.cpp LIBS auriga::sim LABELS sim sweep)
target_compile_definitions(compare_test PRIVATE AURIGASIM_EXE="$<TARGET_FILE:aurigasim>")
add_dependencies(compare_test aurigasim)
find_program(GNU_PARALLEL parallel)
if(GNU_PARALLEL)
  add_test(NAME sweep_parallel_shards_merge
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:aurigasim> -DSRC=${PROJECT_SOURCE_DIR}
      -DOUT=${CMAKE_BINARY_DIR}/test-sweep-parallel -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_parallel_check.cmake)
  set_tests_properties(sweep_parallel_shards_merge PROPERTIES LABELS "sim;sweep" TIMEOUT 600 ENVIRONMENT CI=1)
endif()
# scripts/sweep-slurm.sbatch on a real one-node Slurm cluster (issue 18): opt-in label `slurm`
# (the default test preset leaves it out; scripts/ci-slurm runs it). The fixture starts the
# cluster with scripts/slurm-local and stops it; the cases wait for the scheduler one at a time.
set(slurm_state ${CMAKE_BINARY_DIR}/test-slurm)
set(slurm_script ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm_test.sh)
add_test(NAME slurm_cluster_up COMMAND bash ${slurm_script} up ${slurm_state} $<TARGET_FILE:aurigasim> ${PROJECT_SOURCE_DIR})
add_test(NAME slurm_cluster_down COMMAND bash ${slurm_script} down ${slurm_state} $<TARGET_FILE:aurigasim> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_cluster_up PROPERTIES FIXTURES_SETUP slurm_cluster)
set_tests_properties(slurm_cluster_down PROPERTIES FIXTURES_CLEANUP slurm_cluster)
function(auriga_slurm_case case name)
  add_test(NAME ${name} COMMAND bash ${slurm_script} ${case} ${slurm_state} $<TARGET_FILE:aurigasim> ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED slurm_cluster RESOURCE_LOCK slurm_cluster TIMEOUT 1200)
endfunction()
auriga_slurm_case(array sweep_slurm_array_of_4_shards_merges_to_the_jobs_2_results)
auriga_slurm_case(faults sweep_slurm_resubmitted_array_completes_after_scancel_and_timeout_keeping_finished_runs)
auriga_slurm_case(bad-input sweep_slurm_rejects_bad_arrays_foreign_shard_folders_and_wrong_sizes)
auriga_slurm_case(not-shared sweep_slurm_merge_detects_an_output_folder_not_shared_between_nodes)
set_tests_properties(slurm_cluster_up slurm_cluster_down
  sweep_slurm_array_of_4_shards_merges_to_the_jobs_2_results
  sweep_slurm_resubmitted_array_completes_after_scancel_and_timeout_keeping_finished_runs
  sweep_slurm_rejects_bad_arrays_foreign_shard_folders_and_wrong_sizes
  sweep_slurm_merge_detects_an_output_folder_not_shared_between_nodes
  PROPERTIES LABELS slurm SKIP_RETURN_CODE 77)
# golden baselines of the paper scenarios (scripts/update-golden regenerates them)
foreach(name paper_fig8_full paper_fig8_distance_only)
  add_test(NAME golden_${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:aurigasim> -DSRC=${PROJECT_SOURCE_DIR} -DNAME=${name}
      -DOUT=${CMAKE_BINARY_DIR}/test-golden/${name} -DTOL=5% -P ${PROJECT_SOURCE_DIR}/tests/golden/check_golden.cmake)
  set_tests_properties(golden_${name} PROPERTIES LABELS "golden" TIMEOUT 900 ENVIRONMENT CI=1)
endforeach()
# the sign-detection metrics and closed-loop sign events (issue 12)
auriga_add_test(eval_signs_test SOURCES eval_signs_test.cpp LIBS auriga::sim LABELS sim signs)
# traffic signs (issue 12)
auriga_add_test(signs_test SOURCES signs_test.cpp LIBS auriga::sim LABELS sim signs)
auriga_add_test(eval_signs_run_test SOURCES eval_signs_run_test.cpp LIBS auriga::sim LABELS sim signs)
add_test(NAME aurigasim_eval_signs_runs_and_rejects_bad_input
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:aurigasim> -DOUT=${CMAKE_BINARY_DIR}/test-eval-signs
    -P ${CMAKE_CURRENT_SOURCE_DIR}/eval_signs_check.cmake)
set_tests_properties(aurigasim_eval_signs_runs_and_rejects_bad_input PROPERTIES LABELS "sim;signs" ENVIRONMENT CI=1 TIMEOUT 900)
# parking in closed loop (issue 14)
auriga_add_test(parking_test SOURCES parking_test.cpp LIBS auriga::sim LABELS sim closed_loop parking)
# sensor faults (issue 16)
auriga_add_test(faults_test SOURCES faults_test.cpp LIBS auriga::sim LABELS sim faults)
auriga_add_test(faults_closed_loop_test SOURCES faults_closed_loop_test.cpp LIBS auriga::sim LABELS sim closed_loop faults)
# soak (issue 16): not in the default run (CMakePresets.json excludes the label); 
# ctest --test-dir build -L soak, or AURIGA_SOAK_S=3600 build/tests/sim/soak_test
auriga_add_test(soak_test SOURCES soak_test.cpp LIBS auriga::sim LABELS soak)
