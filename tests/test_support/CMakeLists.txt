# Helpers shared by the tests of several folders (header-only).
add_library(test_support INTERFACE)
target_include_directories(test_support INTERFACE include)
