# Helpers that give every module the same shape: one library per folder with a
# public include/, our warnings as errors, and tests registered with labels.

add_library(hilrig_warnings INTERFACE)
target_compile_options(hilrig_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror
  -Wshadow -Wnon-virtual-dtor)

# hilrig_module(NAME <target> [SOURCES ...] [DEPENDS ...] [PRIVATE_DEPENDS ...])
# Declares the library of the calling folder: sources in src/, headers in include/.
function(hilrig_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  if(M_SOURCES)
    add_library(${M_NAME} STATIC ${M_SOURCES})
    target_include_directories(${M_NAME} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${M_NAME} PUBLIC ${M_DEPENDS} PRIVATE hilrig_warnings ${M_PRIVATE_DEPENDS})
  else()
    add_library(${M_NAME} INTERFACE)
    target_include_directories(${M_NAME} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${M_NAME} INTERFACE ${M_DEPENDS})
  endif()
endfunction()

# hilrig_program(NAME <exe> SOURCES ... DEPENDS ...)
function(hilrig_program)
  cmake_parse_arguments(P "" "NAME" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${P_NAME} ${P_SOURCES})
  target_link_libraries(${P_NAME} PRIVATE hilrig_warnings ${P_DEPENDS})
  set_target_properties(${P_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()

# hilrig_test(NAME <exe> SOURCES ... DEPENDS ... LABELS unit|integration|slow [TIMEOUT s])
# GoogleTest discovery; every discovered test carries the labels. Tests run
# with the source tree's models/ and the binary folder in the environment so
# integration tests can find programs and data without guessing.
function(hilrig_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;DEPENDS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE hilrig_warnings ${T_DEPENDS} GTest::gtest GTest::gmock GTest::gtest_main)
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # Compiled in as well, because a list-valued ENVIRONMENT does not survive
  # gtest_discover_tests (only its first entry arrives).
  target_compile_definitions(${T_NAME} PRIVATE
    HILRIG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HILRIG_TEST_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # Integration tests pace real processes on the wall clock: run them one at a
  # time so a parallel unit test does not starve them on a 2-core machine.
  # Per label, the test programs that carry it: `hilrig_tests_<label>` builds only
  # those (scripts/test --label, the sanitized CI job).
  foreach(label ${T_LABELS})
    set_property(GLOBAL APPEND PROPERTY HILRIG_TESTS_${label} ${T_NAME})
    set_property(GLOBAL APPEND PROPERTY HILRIG_TEST_LABELS ${label})
  endforeach()
  set(serial FALSE)
  if("integration" IN_LIST T_LABELS)
    set(serial TRUE)
  endif()
  gtest_discover_tests(${T_NAME}
    PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT} RUN_SERIAL ${serial}
      ENVIRONMENT "HILRIG_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_TIMEOUT 60)
endfunction()

# hilrig_benchmark(NAME <exe> SOURCES ... DEPENDS ...): Google Benchmark, not in ctest.
function(hilrig_benchmark)
  cmake_parse_arguments(B "" "NAME" "SOURCES;DEPENDS" ${ARGN})
  if(NOT HILRIG_BUILD_BENCHMARKS)
    return()
  endif()
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE hilrig_warnings ${B_DEPENDS} benchmark::benchmark benchmark::benchmark_main)
  set_target_properties(${B_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()

# hilrig_fuzzer(NAME <exe> SOURCES ... DEPENDS ... CORPUS <folder> [DICT <file>])
# A libFuzzer target (only with HILRIG_BUILD_FUZZERS, which instruments every
# library). Its seed corpus and dictionary are listed in BUILD/fuzz/targets.txt,
# one "name corpus dict" line each, which scripts/fuzz runs.
function(hilrig_fuzzer)
  cmake_parse_arguments(F "" "NAME;CORPUS;DICT" "SOURCES;DEPENDS" ${ARGN})
  if(NOT HILRIG_BUILD_FUZZERS)
    return()
  endif()
  add_executable(${F_NAME} ${F_SOURCES})
  target_link_libraries(${F_NAME} PRIVATE hilrig_warnings ${F_DEPENDS})
  target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${F_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  set(dict -)
  if(F_DICT)
    set(dict ${CMAKE_CURRENT_SOURCE_DIR}/${F_DICT})
  endif()
  set_property(GLOBAL APPEND PROPERTY HILRIG_FUZZERS
    "${F_NAME} ${CMAKE_CURRENT_SOURCE_DIR}/${F_CORPUS} ${dict}")
endfunction()

# hilrig_write_fuzzer_list(): BUILD/fuzz/targets.txt, after every test folder was added.
function(hilrig_write_fuzzer_list)
  get_property(fuzzers GLOBAL PROPERTY HILRIG_FUZZERS)
  if(NOT fuzzers)
    return()
  endif()
  list(JOIN fuzzers "\n" lines)
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz/targets.txt "${lines}\n")
  list(TRANSFORM fuzzers REPLACE " .*" "")
  add_custom_target(hilrig_fuzzers)
  add_dependencies(hilrig_fuzzers ${fuzzers})
endfunction()

# hilrig_add_module_folders(): adds every direct subfolder that has a
# CMakeLists.txt, in name order, so a new module needs no edit of its parent.
function(hilrig_add_module_folders)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()

# One target per test label, made after every test folder was added.
function(hilrig_add_label_targets)
  get_property(labels GLOBAL PROPERTY HILRIG_TEST_LABELS)
  list(REMOVE_DUPLICATES labels)
  foreach(label ${labels})
    get_property(tests GLOBAL PROPERTY HILRIG_TESTS_${label})
    add_custom_target(hilrig_tests_${label})
    add_dependencies(hilrig_tests_${label} ${tests})
    list(APPEND all ${tests})
  endforeach()
  # Every test program (and the programs they start), without the benchmarks.
  add_custom_target(hilrig_tests)
  add_dependencies(hilrig_tests ${all})
endfunction()
