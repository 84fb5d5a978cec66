# Tests of master/, one folder per folder of master/. A single file names all the targets, so
# their names, labels and places in the build tree (build/tests/master/<target>) stay put.

# neat/: the genome operators, the population and the search modes.
ribo_add_test(neat_core_test LABEL unit
  SOURCES neat/crossover_test.cc neat/mutation_test.cc neat/neat_test.cc neat/search_test.cc
          neat/speciation_test.cc
  LIBS ribo_neat ribo_domains)
ribo_add_test(neat_proto_test LABEL unit
  SOURCES neat/neat_proto_test.cc
  LIBS ribo_neat_proto ribo_domains ribo_schema_walk)

# domains/: the problems NEAT is run on.
ribo_add_test(domains_test LABEL unit
  SOURCES domains/domains_test.cc
  LIBS ribo_domains)

# sweep/: the plan, the pure core, the outcome cache, progress and the assessment of outcomes.
ribo_add_test(sweep_core_test LABEL unit
  SOURCES sweep/sweep_plan_test.cc sweep/sweep_core_test.cc sweep/outcome_cache_test.cc
          sweep/sweep_progress_test.cc sweep/assess_outcome_test.cc sweep/rescore_plan_test.cc
          sweep/sweep_history_test.cc sweep/sweep_summary_test.cc
  LIBS ribo_sweep_core ribo_worker_job)

# cluster/: the dispatcher (pure core, verification, socket shell) and the endpoint policy.
ribo_add_test(dispatcher_core_test LABEL unit
  SOURCES cluster/dispatcher_core_test.cc cluster/verification_test.cc
  LIBS ribo_dispatcher_core)
ribo_add_test(dispatcher_test LABEL integration
  SOURCES cluster/dispatcher_test.cc
  LIBS ribo_sweep)
ribo_add_test(cluster_policy_test LABEL unit
  SOURCES cluster/cluster_policy_test.cc sweep/progress_line_test.cc
  LIBS ribo_sweep)
ribo_add_test(sweep_metrics_test LABEL unit
  SOURCES sweep/sweep_metrics_test.cc
  LIBS ribo_sweep)
ribo_add_test(sweep_dir_test LABEL unit
  SOURCES sweep/sweep_dir_test.cc
  LIBS ribo_sweep)

# report/: the statistics, the report's data and the claims.
# The statistics against SciPy (Debian's python3-scipy) on fixed samples.
add_executable(statistics_reference report/statistics_reference.cc)
target_link_libraries(statistics_reference PRIVATE ribo_report_core ribo_warnings)
add_test(NAME statistics_against_scipy
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/statistics_reference_test.py
          $<TARGET_FILE:statistics_reference>)
set_tests_properties(statistics_against_scipy PROPERTIES LABELS unit TIMEOUT 60)
ribo_add_test(report_test LABEL unit
  SOURCES report/statistics_test.cc report/report_data_test.cc report/claims_test.cc
    report/physics_checks_test.cc report/joined_sweeps_test.cc
  LIBS ribo_report_core)

# Figures rendered by gnuplot (a process, hence not a unit test).
ribo_add_test(figure_render_test LABEL integration
  SOURCES report/figure_render_test.cc
  LIBS ribo_report_core)

# process/: real ribo-master and ribo-worker processes on loopback, driven through the
# reference sweep; they test the binaries as a whole rather than one folder of master/.
ribo_add_test(sweep_process_test LABEL multiprocess TIMEOUT 300
  SOURCES process/sweep_process_test.cc process/reference_sweep.cc
  LIBS ribo_sweep ribo_worker_job ribo_test_support)
add_dependencies(sweep_process_test ribo-master ribo-worker)
# What the master prints on a pseudo-terminal and on a pipe (Debian's python3).
add_test(NAME terminal_display
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/process/terminal_display_test.py
          $<TARGET_FILE:ribo-master>)
set_tests_properties(terminal_display PROPERTIES LABELS multiprocess TIMEOUT 300)
ribo_add_test(rescore_process_test LABEL multiprocess TIMEOUT 300
  SOURCES process/rescore_process_test.cc process/reference_sweep.cc
  LIBS ribo_sweep ribo_worker_job ribo_test_support)
add_dependencies(rescore_process_test ribo-master ribo-worker)
ribo_add_test(cluster_security_test LABEL multiprocess TIMEOUT 300
  SOURCES process/cluster_security_test.cc process/reference_sweep.cc
  LIBS ribo_sweep ribo_worker_job ribo_test_support)
add_dependencies(cluster_security_test ribo-master ribo-worker)
ribo_add_test(hostile_worker_test LABEL multiprocess TIMEOUT 300
  SOURCES process/hostile_worker_test.cc process/reference_sweep.cc
  LIBS ribo_sweep ribo_worker_job ribo_test_support)
add_dependencies(hostile_worker_test ribo-master ribo-worker)

# The sweep database (DIR/results.sqlite) for real: workers and the master killed, a reader
# polling, the rows against the run CSVs, and `ribo-master export` against the live database.
add_test(NAME SweepDatabase.SurvivesKillsWithWholeGenerationsAndExportsTheSame
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/process/database_test.py
    $<TARGET_FILE:ribo-master> $<TARGET_FILE:ribo-worker>)
set_tests_properties(SweepDatabase.SurvivesKillsWithWholeGenerationsAndExportsTheSame
  PROPERTIES LABELS multiprocess TIMEOUT 300)
