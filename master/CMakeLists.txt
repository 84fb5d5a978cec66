# master/: CPPN-NEAT as a pure core over an evaluation seam, then the sweep dispatcher and CLI.

# The NEAT core: pure code over the evaluation seam; no sockets, files, logging or clocks.
add_library(ribo_neat STATIC
  neat/crossover.cc
  neat/in_process.cc
  neat/innovation.cc
  neat/mutation.cc
  neat/neat.cc
  neat/neat_config.cc
  neat/speciation.cc)
target_link_libraries(ribo_neat PUBLIC ribo_common PRIVATE ribo_warnings)

# NEAT config and run state <-> schema messages.
add_library(ribo_neat_proto STATIC neat/neat_proto.cc)
target_link_libraries(ribo_neat_proto PUBLIC ribo_neat ribo_common_proto PRIVATE ribo_warnings)

# Problems with known solutions, and repeated runs on them.
add_library(ribo_domains STATIC
  domains/fold_target.cc
  domains/trials.cc
  domains/xor.cc)
target_link_libraries(ribo_domains PUBLIC ribo_neat PRIVATE ribo_warnings)

# Sweeps as pure code: the plan, the runs, the job source with its cache.
add_library(ribo_sweep_core STATIC
  sweep/run_driver.cc
  sweep/sweep_core.cc
  sweep/sweep_plan.cc)
target_link_libraries(ribo_sweep_core PUBLIC ribo_neat_proto ribo_worker_job ribo_envelope
  PRIVATE ribo_warnings)

# The shells: the dispatcher socket, local workers, the sweep directory, the main loop.
add_library(ribo_sweep STATIC
  cluster/dispatcher.cc
  cluster/endpoint_policy.cc
  cluster/local_workers.cc
  cluster/zap_handler.cc
  sweep/progress_line.cc
  sweep/run_sweep.cc
  sweep/sweep_dir.cc)
target_link_libraries(ribo_sweep PUBLIC ribo_sweep_core ribo_envelope ribo_curve cppzmq spdlog::spdlog
  PRIVATE ribo_warnings)

add_executable(ribo-master main.cc cli/keygen_command.cc cli/sweep_commands.cc)
target_link_libraries(ribo-master PRIVATE ribo_sweep ribo_domains ribo_neat_proto ribo_common_cli
  ribo_warnings)

if(RIBO_BUILD_BENCHMARKS)
  add_executable(ribo-neat-bench bench/neat_bench.cc)
  target_link_libraries(ribo-neat-bench PRIVATE ribo_domains CLI11::CLI11 ribo_warnings)
  add_executable(ribo-bench-dispatch bench/dispatch_bench.cc)
  target_link_libraries(ribo-bench-dispatch PRIVATE ribo_sweep CLI11::CLI11 ribo_warnings)
endif()
