# auriga_add_test(NAME SOURCES file... LIBS target... [LABELS label...])
# One GoogleTest executable registered with CTest, test by test.
include_guard(GLOBAL)
include(GoogleTest)
find_package(GTest REQUIRED)

function(auriga_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} auriga::test_support GTest::gtest GTest::gtest_main
    auriga::options)
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "AURIGA_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_TIMEOUT 60)
endfunction()

# auriga_add_benchmark(NAME SOURCES file... LIBS target...)
function(auriga_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  find_package(benchmark REQUIRED)
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main
    auriga::options)
endfunction()
