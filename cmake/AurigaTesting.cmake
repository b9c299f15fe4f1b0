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
    PROPERTIES ENVIRONMENT "AURIGA_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_TIMEOUT 60)
  # every label on every discovered test: PROPERTIES above would split a label list into
  # key/value pairs, so the labels are set by a script CTest includes after the discovered tests
  # (it sees their names in ${name}_TESTS)
  if(T_LABELS)
    set(script ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
    file(WRITE ${script}
      "foreach(t IN LISTS ${name}_TESTS)\n  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${T_LABELS}\")\nendforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
  endif()
endfunction()

# auriga_add_benchmark(NAME SOURCES file... LIBS target...)
function(auriga_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  find_package(benchmark REQUIRED)
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main
    auriga::options)
endfunction()
