# Compiler settings shared by every AurigaSim target (and by stack/ on its own).
include_guard(GLOBAL)

add_library(auriga_options INTERFACE)
add_library(auriga::options ALIAS auriga_options)
target_compile_options(auriga_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wno-missing-field-initializers -ffp-contract=off>)

# libFuzzer targets (tests/fuzz): needs clang; the `fuzz` preset sets it with the sanitizers
option(AURIGA_FUZZ "build the fuzz targets with libFuzzer (clang)" OFF)
if(AURIGA_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "AURIGA_FUZZ needs clang (cmake --preset fuzz; scripts/install-deps --fuzz)")
endif()
