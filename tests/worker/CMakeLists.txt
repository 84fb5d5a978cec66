# Tests of worker/.
ribo_add_test(worker_sim_tests LABEL unit
  SOURCES simulate_test.cc body_plan_test.cc broad_phase_test.cc contact_rule_test.cc controller_test.cc
          terrain_test.cc
  LIBS ribo_sim)
ribo_add_test(worker_job_tests LABEL unit
  SOURCES evaluate_job_test.cc
  LIBS ribo_worker_job)
ribo_add_test(worker_session_tests LABEL unit
  SOURCES session_test.cc
  LIBS ribo_worker_session)
ribo_add_test(worker_serve_tests LABEL integration
  SOURCES evaluator_thread_test.cc
  LIBS ribo_worker_serve)
ribo_add_test(worker_replay_tests LABEL unit
  SOURCES trajectory_recorder_test.cc
  LIBS ribo_worker_replay ribo_worker_job)
ribo_add_test(worker_video_tests LABEL unit
  SOURCES video_test.cc
  LIBS ribo_video ribo_common_cli)

# Reading meshes back and checking them (closed, outward), for the export tests.
add_library(ribo_mesh_check STATIC mesh_check.cc)
target_link_libraries(ribo_mesh_check PUBLIC ribo_common PRIVATE ribo_warnings)
ribo_add_test(worker_export_tests LABEL unit
  SOURCES mesh_test.cc print_sequence_test.cc
  LIBS ribo_export ribo_mesh_check)

ribo_add_test(worker_cli_tests LABEL multiprocess
  SOURCES worker_cli_test.cc replay_export_cli_test.cc
  LIBS ribo_test_support ribo_mesh_check ribo_common_proto)
add_dependencies(worker_cli_tests ribo-worker)
if(TARGET ribo-master)  # Not in a worker-only build (RIBO_BUILD_MASTER=OFF).
  add_dependencies(worker_cli_tests ribo-master)
endif()
target_compile_definitions(worker_cli_tests PRIVATE RIBO_PROJECT_VERSION="${PROJECT_VERSION}")
ribo_add_test(engine_comparison_tests LABEL integration
  SOURCES engine_comparison_test.cc
  LIBS ribo_sim
  TIMEOUT 300)

# A real worker against a fake master that misbehaves.
ribo_add_test(hostile_master_tests LABEL multiprocess
  SOURCES hostile_master_test.cc
  LIBS ribo_test_support ribo_envelope cppzmq)
add_dependencies(hostile_master_tests ribo-worker)
