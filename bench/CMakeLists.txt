# bench/: the benchmarks, programs that print figures (docs/performance.md quotes them). Nothing
# outside bench/ includes or links them; their one test checks the robots shipped in robots/.

# Robots to evaluate: seeded random patterns, or evolved ones (robots/, or a sweep's checkpoints).
add_library(ribo_bench_patterns STATIC pattern_set.cc recorded_robots.cc)
target_link_libraries(ribo_bench_patterns PUBLIC ribo_sim ribo_common_proto CLI11::CLI11
  PRIVATE ribo_worker_job ribo_warnings)

# The worker's simulation: time and instructions per evaluation, and the engines' agreement.
add_executable(ribo-bench-eval eval_bench.cc)
target_link_libraries(ribo-bench-eval PRIVATE ribo_bench_patterns ribo_warnings)
add_executable(ribo-bench-agreement agreement_bench.cc)
target_link_libraries(ribo-bench-agreement PRIVATE ribo_bench_patterns ribo_warnings)

if(RIBO_BUILD_MASTER)
  # NEAT and the search modes, without tcmalloc: they measure glibc's heap.
  add_executable(ribo-bench-neat neat_bench.cc)
  target_link_libraries(ribo-bench-neat PRIVATE ribo_domains CLI11::CLI11 ribo_warnings)
  add_executable(ribo-bench-search search_bench.cc)
  target_link_libraries(ribo-bench-search PRIVATE ribo_sweep_core CLI11::CLI11 ribo_warnings)

  add_executable(ribo-bench-cache cache_bench.cc)
  target_link_libraries(ribo-bench-cache PRIVATE ribo_sweep_core ribo_warnings)
  # The master's decoding and dispatching, with tcmalloc as ribo-master has it.
  add_executable(ribo-bench-decode decode_bench.cc)
  target_link_libraries(ribo-bench-decode PRIVATE ribo_sweep_core CLI11::CLI11 ribo_warnings)
  add_executable(ribo-bench-dispatch dispatch_bench.cc)
  target_link_libraries(ribo-bench-dispatch PRIVATE ribo_sweep CLI11::CLI11 ribo_warnings)
  if(TARGET PkgConfig::TCMALLOC)
    target_link_libraries(ribo-bench-decode PRIVATE PkgConfig::TCMALLOC)
    target_link_libraries(ribo-bench-dispatch PRIVATE PkgConfig::TCMALLOC)
  endif()
endif()

if(RIBO_BUILD_TESTS)
  # The robots shipped for ribo-bench-eval --robots stay readable as the schema evolves.
  ribo_add_test(recorded_robots_test LABEL unit
    SOURCES recorded_robots_test.cc
    LIBS ribo_bench_patterns ribo_worker_job)
endif()
