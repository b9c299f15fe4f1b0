# tests of stack/: one auriga_add_test per suite
auriga_add_test(stack_control_test SOURCES control_test.cpp LIBS auriga::stack)
auriga_add_test(stack_heading_fusion_test SOURCES heading_fusion_test.cpp LIBS auriga::stack)
auriga_add_test(stack_pipeline_test SOURCES pipeline_test.cpp LIBS auriga::stack)
# lane perception (issue 5)
auriga_add_test(stack_lane_pipeline_test SOURCES lane_pipeline_test.cpp LIBS auriga::stack)
auriga_add_test(stack_ribbon_tracker_test SOURCES ribbon_tracker_test.cpp LIBS auriga::stack)
auriga_add_test(stack_base_points_test SOURCES base_points_test.cpp LIBS auriga::stack)
