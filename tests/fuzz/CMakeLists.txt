# libFuzzer targets for what peers and files feed the programs (tests/fuzz/run.sh builds and runs
# them). Built only with -DRIBO_FUZZ=ON, with clang, in a build whose libraries are instrumented:
# -DRIBO_SANITIZE="address;undefined;fuzzer-no-link" -DRIBO_BUILD_TESTS=OFF.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "RIBO_FUZZ needs clang (CXX=clang++)")
endif()

function(ribo_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} ribo_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

ribo_add_fuzzer(ribo-fuzz-envelope envelope_fuzz.cc ribo_envelope ribo_worker_job)
ribo_add_fuzzer(ribo-fuzz-job job_fuzz.cc ribo_worker_job)
ribo_add_fuzzer(ribo-fuzz-genome genome_fuzz.cc ribo_common_proto)
ribo_add_fuzzer(ribo-fuzz-sweep sweep_fuzz.cc ribo_report_core)
add_custom_target(ribo_fuzzers DEPENDS ribo-fuzz-envelope ribo-fuzz-job ribo-fuzz-genome
  ribo-fuzz-sweep)
