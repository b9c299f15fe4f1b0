# The field-list archives (YAML load/save with precise errors, overrides, key reference).
add_library(auriga_sim_archive src/archive.cpp)
add_library(auriga::sim_archive ALIAS auriga_sim_archive)
target_include_directories(auriga_sim_archive PUBLIC include)
target_link_libraries(auriga_sim_archive PUBLIC yaml-cpp auriga::fields_yaml PRIVATE auriga::options auriga::yaml_duplicate_keys)

# The run's record, metrics and gnuplot figures.
add_library(auriga_sim_report src/recorder.cpp src/plot.cpp src/sweep.cpp src/compare.cpp)
add_library(auriga::sim_report ALIAS auriga_sim_report)
target_include_directories(auriga_sim_report PUBLIC include)
target_link_libraries(auriga_sim_report PUBLIC auriga::tracks auriga::sim_archive
  PRIVATE auriga::options nlohmann_json::nlohmann_json)

# Bullet world, vehicle, actuators, sensors, scheduler, closed loop, recorder, CLI.
add_library(auriga_sim
  src/world.cpp
  src/actors.cpp
  src/vehicle.cpp
  src/actuators.cpp
  src/sensors.cpp
  src/faults.cpp
  src/scheduler.cpp
  src/ground_truth.cpp
  src/vehicle_sim.cpp
  src/scenario.cpp
  src/rules.cpp
  src/runner.cpp
  src/parking.cpp
  src/eval_lanes.cpp
  src/signs/yolo_dataset.cpp
  src/signs/sign_tools.cpp
  src/eval_signs.cpp
  src/dataset_signs.cpp
  src/eval_signs_run.cpp
  src/truth_pictures.cpp
)
add_library(auriga::sim ALIAS auriga_sim)
target_include_directories(auriga_sim PUBLIC include ${BULLET_INCLUDE_DIRS})
target_link_libraries(auriga_sim
  PUBLIC auriga::sim_archive auriga::sim_report auriga::tracks auriga::render auriga::stack ${BULLET_LIBRARIES}
  PRIVATE auriga::options yaml-cpp nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs opencv_videoio)

# the command line: one file per subcommand group
add_executable(aurigasim
  app/main.cpp
  app/cmd_track.cpp
  app/cmd_drive.cpp
  app/cmd_render.cpp
  app/cmd_lanes.cpp
  app/cmd_run.cpp
  app/cmd_eval.cpp
  app/cmd_signs.cpp
  app/cmd_dataset.cpp
)
target_link_libraries(aurigasim PRIVATE auriga::sim auriga::options CLI11::CLI11
  nlohmann_json::nlohmann_json yaml-cpp opencv_imgcodecs opencv_videoio opencv_calib3d)
install(TARGETS aurigasim RUNTIME DESTINATION bin)
