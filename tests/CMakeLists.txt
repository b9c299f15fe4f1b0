include(${PROJECT_SOURCE_DIR}/cmake/AurigaTesting.cmake)

# shared test utilities (paths to the source tree and ../shared, temp dirs)
add_library(auriga_test_support STATIC support/test_support.cpp)
add_library(auriga::test_support ALIAS auriga_test_support)
target_include_directories(auriga_test_support PUBLIC support)
target_link_libraries(auriga_test_support PUBLIC GTest::gtest auriga::options)
target_compile_definitions(auriga_test_support PRIVATE
  AURIGA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(tracks)
add_subdirectory(render)
add_subdirectory(sim)
add_subdirectory(stack)
add_subdirectory(fuzz)

# stack/ must configure and build on its own with OpenCV and Eigen only
add_test(NAME stack_standalone_build
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/stack -DBIN=${CMAKE_BINARY_DIR}/stack-standalone
    -P ${PROJECT_SOURCE_DIR}/cmake/BuildStandaloneStack.cmake)
set_tests_properties(stack_standalone_build PROPERTIES LABELS "build" TIMEOUT 900)
