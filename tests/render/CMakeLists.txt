# tests of render/: one auriga_add_test per suite
auriga_add_test(render_renderer_test SOURCES renderer_test.cpp
  LIBS auriga::render opencv_imgproc opencv_imgcodecs opencv_calib3d LABELS render)
