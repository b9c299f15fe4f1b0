# tests of render/: one auriga_add_test per suite
auriga_add_test(render_renderer_test SOURCES renderer_test.cpp
  LIBS auriga::render opencv_imgproc opencv_imgcodecs opencv_calib3d LABELS render)
# the contact sheet of docs/render.md (not a test): render_contact_sheet OUT_DIR [SIGN_DIR]
add_executable(render_contact_sheet contact_sheet.cpp)
target_link_libraries(render_contact_sheet PRIVATE auriga::render auriga::stack opencv_imgproc opencv_imgcodecs auriga::options)
# the comparison picture of docs/render.md "What real roads show": render_realism_sheet OUT.png
add_executable(render_realism_sheet realism_sheet.cpp)
target_link_libraries(render_realism_sheet PRIVATE auriga::render auriga::tracks opencv_imgproc opencv_imgcodecs)
auriga_add_test(render_scene_test SOURCES scene_test.cpp
  LIBS auriga::render auriga::tracks opencv_imgproc opencv_imgcodecs LABELS render)
auriga_add_test(render_context_test SOURCES context_test.cpp
  LIBS auriga::render auriga::tracks LABELS render)
# the renderer and scene suites once more, every renderer on the EGL backend (the discovered
# tests above run on the default, OSMesa): one CTest per suite, the whole binary
foreach(suite render_renderer_test render_scene_test)
  add_test(NAME ${suite}_on_egl COMMAND ${suite})
  set_tests_properties(${suite}_on_egl PROPERTIES LABELS "render;egl" WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    ENVIRONMENT "AURIGA_GL=egl;AURIGA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
auriga_add_benchmark(bench_render SOURCES bench_render.cpp LIBS auriga::render auriga::tracks)
auriga_add_test(render_scene_features_test SOURCES scene_features_test.cpp
  LIBS auriga::render auriga::tracks LABELS render)
