# Off-screen camera renderer: knows tracks and props, not physics or the stack.
add_library(auriga_render
  src/context.cpp
  src/scene.cpp
  src/scene_road.cpp
  src/camera.cpp
  src/lighting.cpp
  src/renderer.cpp
)
add_library(auriga::render ALIAS auriga_render)
target_include_directories(auriga_render PUBLIC include)
target_link_libraries(auriga_render
  PUBLIC auriga::tracks opencv_core
  PRIVATE auriga::options PkgConfig::OSMESA opencv_imgproc opencv_imgcodecs)
