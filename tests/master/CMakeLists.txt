# Tests of master/ (NEAT and the sweep dispatcher).
ribo_add_test(neat_core_test LABEL unit
  SOURCES crossover_test.cc mutation_test.cc neat_test.cc search_test.cc speciation_test.cc
  LIBS ribo_neat ribo_domains)
ribo_add_test(neat_proto_test LABEL unit
  SOURCES neat_proto_test.cc
  LIBS ribo_neat_proto ribo_domains ribo_schema_walk)
ribo_add_test(domains_test LABEL unit
  SOURCES domains_test.cc
  LIBS ribo_domains)
ribo_add_test(sweep_core_test LABEL unit
  SOURCES sweep_plan_test.cc sweep_core_test.cc outcome_cache_test.cc sweep_progress_test.cc
          assess_outcome_test.cc
  LIBS ribo_sweep_core ribo_worker_job)
ribo_add_test(dispatcher_core_test LABEL unit
  SOURCES dispatcher_core_test.cc verification_test.cc
  LIBS ribo_dispatcher_core)
ribo_add_test(dispatcher_test LABEL integration
  SOURCES dispatcher_test.cc
  LIBS ribo_sweep)
ribo_add_test(cluster_policy_test LABEL unit
  SOURCES cluster_policy_test.cc
  LIBS ribo_sweep)
ribo_add_test(sweep_process_test LABEL multiprocess TIMEOUT 300
  SOURCES sweep_process_test.cc reference_sweep.cc
  LIBS ribo_sweep ribo_worker_job ribo_test_support)
add_dependencies(sweep_process_test ribo-master ribo-worker)
ribo_add_test(report_test LABEL unit
  SOURCES statistics_test.cc report_data_test.cc claims_test.cc
  LIBS ribo_report_core)
ribo_add_test(cluster_security_test LABEL multiprocess TIMEOUT 300
  SOURCES cluster_security_test.cc reference_sweep.cc
  LIBS ribo_sweep ribo_worker_job ribo_test_support)
add_dependencies(cluster_security_test ribo-master ribo-worker)
ribo_add_test(hostile_worker_test LABEL multiprocess TIMEOUT 300
  SOURCES hostile_worker_test.cc reference_sweep.cc
  LIBS ribo_sweep ribo_worker_job ribo_test_support)
add_dependencies(hostile_worker_test ribo-master ribo-worker)
