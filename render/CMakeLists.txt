# Off-screen camera renderer: knows tracks and props, not physics or the stack.

# The official BFMC sign artwork (assets/signs, MIT, LICENSE beside it) compiled into the
# library: sign_artwork_data.cpp holds the PNG bytes, decoded by official_sign_texture().
set(AURIGA_SIGN_ART stop parking priority crosswalk highway_entrance highway_exit roundabout one_way no_entry)
list(TRANSFORM AURIGA_SIGN_ART PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/assets/signs/)
list(TRANSFORM AURIGA_SIGN_ART APPEND .png)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/sign_artwork_data.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/sign_artwork_data.cpp
          -DNAMESPACE=auriga::render::detail -DFUNCTION=embedded_sign_png
          "-DFILES=${AURIGA_SIGN_ART}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${AURIGA_SIGN_ART} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the official sign artwork"
  VERBATIM)
add_library(auriga_render
  src/context.cpp
  src/scene.cpp
  src/scene_road.cpp
  src/camera.cpp
  src/lighting.cpp
  src/renderer.cpp
  src/sign_artwork.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/sign_artwork_data.cpp
)
add_library(auriga::render ALIAS auriga_render)
target_include_directories(auriga_render PUBLIC include)
target_link_libraries(auriga_render
  PUBLIC auriga::tracks opencv_core
  PRIVATE auriga::options PkgConfig::OSMESA PkgConfig::EGL opencv_imgproc opencv_imgcodecs)
