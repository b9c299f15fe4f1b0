# The robot's stack: OpenCV and Eigen only. Builds inside AurigaSim or on its own:
#   cmake -S stack -B build-stack && cmake --build build-stack
cmake_minimum_required(VERSION 3.25)
project(AurigaStack VERSION 0.1.0 LANGUAGES CXX)

if(PROJECT_IS_TOP_LEVEL)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../cmake/AurigaOptions.cmake OPTIONAL RESULT_VARIABLE _opts)
  if(NOT _opts)
    add_library(auriga_options INTERFACE)
    target_compile_options(auriga_options INTERFACE -Wall -Wextra -ffp-contract=off)
  endif()
  find_package(Eigen3 REQUIRED NO_MODULE)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d ml objdetect dnn)
endif()

add_library(auriga_stack
  src/preprocess.cpp
  src/calibration.cpp
  src/storage_guard.cpp
  src/base_points.cpp
  src/ribbon_tracker.cpp
  src/sliding_window_tracker.cpp
  src/dbscan_tracker.cpp
  src/lane_fit.cpp
  src/lane_identity.cpp
  src/lane_pipeline.cpp
  src/debug_view.cpp
  src/control.cpp
  src/heading_fusion.cpp
  src/behaviour.cpp
  src/road_marks.cpp
  src/lane_obstacle.cpp
  src/pipeline.cpp
  src/signs/signs.cpp
  src/signs/classic.cpp
  src/signs/yolo_onnx.cpp
  src/parking/roadside.cpp
  src/parking/planner.cpp
  src/parking/sequence.cpp
)
add_library(auriga::stack ALIAS auriga_stack)
set_target_properties(auriga_stack PROPERTIES EXPORT_NAME stack)
target_include_directories(auriga_stack PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(auriga_stack PUBLIC cxx_std_20)
# the layering rule: OpenCV and Eigen, nothing else
target_link_libraries(auriga_stack
  PUBLIC Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d opencv_ml opencv_objdetect opencv_dnn
  PRIVATE $<BUILD_INTERFACE:auriga_options>)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS auriga_stack EXPORT AurigaStackTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT AurigaStackTargets NAMESPACE auriga::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/AurigaStack)
configure_package_config_file(cmake/AurigaStackConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/AurigaStackConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/AurigaStack)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/AurigaStackConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/AurigaStackConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/AurigaStackConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/AurigaStack)
