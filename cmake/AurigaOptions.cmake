# Compiler settings shared by every AurigaSim target (and by stack/ on its own).
include_guard(GLOBAL)

add_library(auriga_options INTERFACE)
add_library(auriga::options ALIAS auriga_options)
target_compile_options(auriga_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wno-missing-field-initializers -ffp-contract=off>)
