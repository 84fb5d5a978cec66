# Tests of common/.
ribo_add_test(common_unit_tests LABEL unit
  SOURCES activation_test.cc network_test.cc fold_pattern_test.cc decode_test.cc
          geometry_test.cc fold_collision_test.cc ribbon_config_test.cc rng_test.cc
          sample_statistics_test.cc log_limiter_test.cc self_avoiding_test.cc terrain_test.cc
          hinge_drive_test.cc result_test.cc morphology_test.cc number_text_test.cc
  LIBS ribo_common)
ribo_add_test(common_proto_tests LABEL unit
  SOURCES convert_test.cc text_locator_test.cc model_version_test.cc
  LIBS ribo_common_proto ribo_schema_walk)
ribo_add_test(common_envelope_test LABEL unit
  SOURCES envelope_test.cc
  LIBS ribo_envelope)
ribo_add_test(common_curve_keys_test LABEL unit
  SOURCES curve_keys_test.cc
  LIBS ribo_curve ribo_test_support)
ribo_add_test(common_status_server_test LABEL unit
  SOURCES status_server_test.cc
  LIBS ribo_status_server)
# Starts real child processes (sh, cat), hence not a unit test.
ribo_add_test(common_child_process_test LABEL integration
  SOURCES child_process_test.cc
  LIBS ribo_child_process)
