# Road geometry: pure Eigen; OpenCV only for map images, yaml-cpp for road files.
add_library(auriga_tracks
  src/centerline.cpp
  src/road.cpp
  src/generator.cpp
  src/presets.cpp
  src/io.cpp
  src/props.cpp
  src/features.cpp
)
add_library(auriga::tracks ALIAS auriga_tracks)
target_include_directories(auriga_tracks PUBLIC include)
target_link_libraries(auriga_tracks
  PUBLIC Eigen3::Eigen
  PRIVATE auriga::options opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp)

# yaml_duplicate_keys.hpp alone (header-only, yaml-cpp): the loaders of sim_archive use it too
add_library(auriga_yaml_duplicate_keys INTERFACE)
add_library(auriga::yaml_duplicate_keys ALIAS auriga_yaml_duplicate_keys)
target_include_directories(auriga_yaml_duplicate_keys INTERFACE include)
target_link_libraries(auriga_yaml_duplicate_keys INTERFACE yaml-cpp)

# fields_yaml.hpp alone (header-only, yaml-cpp): the fields() archives of road files, which
# sim_archive uses for scenarios
add_library(auriga_fields_yaml INTERFACE)
add_library(auriga::fields_yaml ALIAS auriga_fields_yaml)
target_include_directories(auriga_fields_yaml INTERFACE include)
target_link_libraries(auriga_fields_yaml INTERFACE yaml-cpp)
