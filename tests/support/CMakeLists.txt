# Helpers for tests that run the real binaries.
add_library(ribo_test_support STATIC subprocess.cc)
target_include_directories(ribo_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(ribo_test_support PRIVATE RIBO_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(ribo_test_support PRIVATE ribo_warnings)

# Descriptor walks for schema round-trip tests.
add_library(ribo_schema_walk STATIC schema_walk.cc)
target_include_directories(ribo_schema_walk PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ribo_schema_walk PUBLIC ribo_proto PRIVATE ribo_warnings)
