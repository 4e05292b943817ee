# Warning flags for pdeode's own targets (never for consumers).
add_library(pdeode_warnings INTERFACE)
target_compile_options(pdeode_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)
