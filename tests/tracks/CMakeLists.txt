# tests of tracks/: one auriga_add_test per suite
auriga_add_test(tracks_centerline_test SOURCES centerline_test.cpp LIBS auriga::tracks LABELS tracks)
auriga_add_test(tracks_generator_test SOURCES generator_test.cpp LIBS auriga::tracks LABELS tracks)
auriga_add_test(tracks_road_test SOURCES road_test.cpp LIBS auriga::tracks LABELS tracks)
auriga_add_test(tracks_io_test SOURCES io_test.cpp LIBS auriga::tracks opencv_imgcodecs LABELS tracks)
auriga_add_benchmark(bench_tracks SOURCES bench_tracks.cpp LIBS auriga::tracks)
auriga_add_test(tracks_features_test SOURCES features_test.cpp LIBS auriga::tracks opencv_imgcodecs LABELS tracks)
