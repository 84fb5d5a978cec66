# Tests of worker/.
ribo_add_test(worker_sim_tests LABEL unit
  SOURCES simulate_test.cc body_plan_test.cc broad_phase_test.cc
  LIBS ribo_sim)
ribo_add_test(worker_job_tests LABEL unit
  SOURCES evaluate_job_test.cc
  LIBS ribo_worker_job)
ribo_add_test(worker_cli_tests LABEL multiprocess
  SOURCES worker_cli_test.cc
  LIBS ribo_test_support)
add_dependencies(worker_cli_tests ribo-worker)
ribo_add_test(engine_comparison_tests LABEL integration
  SOURCES engine_comparison_test.cc
  LIBS ribo_sim
  TIMEOUT 300)
