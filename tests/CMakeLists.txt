# tests/: GoogleTest suites mirroring the sources. ctest labels: unit (no sockets or processes),
# integration (one process, inproc sockets), multiprocess (real binaries on loopback).

# ribo_add_test(NAME LABEL label SOURCES ... LIBS ... [TIMEOUT seconds])
function(ribo_add_test name)
  cmake_parse_arguments(arg "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 60)
  endif()
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest_main GTest::gmock ribo_warnings)
  target_compile_definitions(${name} PRIVATE
    RIBO_BINARY_DIR="${PROJECT_BINARY_DIR}" RIBO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name}
    PROPERTIES LABELS ${arg_LABEL} TIMEOUT ${arg_TIMEOUT}
    DISCOVERY_TIMEOUT 30)
endfunction()

add_subdirectory(support)
add_subdirectory(common)
add_subdirectory(worker)
# Without ribo-master (RIBO_BUILD_MASTER=OFF) the tests of master/ and of the report are left
# out; tests/deploy/ keeps those that need no master.
if(RIBO_BUILD_MASTER)
  add_subdirectory(master)
  add_subdirectory(report)
  add_subdirectory(python)
  add_subdirectory(docs)
endif()
add_subdirectory(deploy)

# The layers of the tree on the sources and the linked programs (docs/design.md "Layers").
add_test(NAME layers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.py
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(layers PROPERTIES LABELS integration TIMEOUT 60)
