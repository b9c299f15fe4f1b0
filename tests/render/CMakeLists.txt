# tests of render/: one auriga_add_test per suite
auriga_add_test(render_renderer_test SOURCES renderer_test.cpp
  LIBS auriga::render opencv_imgproc opencv_imgcodecs opencv_calib3d LABELS render)
# the contact sheet of docs/render.md (not a test): render_contact_sheet OUT_DIR [SIGN_DIR]
add_executable(render_contact_sheet contact_sheet.cpp)
target_link_libraries(render_contact_sheet PRIVATE auriga::render auriga::stack opencv_imgproc opencv_imgcodecs auriga::options)
auriga_add_test(render_scene_test SOURCES scene_test.cpp
  LIBS auriga::render auriga::tracks opencv_imgproc opencv_imgcodecs LABELS render)
auriga_add_benchmark(bench_render SOURCES bench_render.cpp LIBS auriga::render auriga::tracks)
