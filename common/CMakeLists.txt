# common/: pure values and math (CPPN, ribbon decoding and geometry, RNG), and proto conversion.

# The pure core: no protobuf, sockets, files or logging.
add_library(ribo_common STATIC
  cppn/activation.cc
  cppn/genome.cc
  cppn/network.cc
  ribbon/box_overlap.cc
  ribbon/decode.cc
  ribbon/fold_collision.cc
  ribbon/fold_pattern.cc
  ribbon/geometry.cc
  ribbon/morphology.cc
  ribbon/ribbon_config.cc
  ribbon/seed_genome.cc
  ribbon/self_avoiding.cc
  sim/hinge_drive.cc
  sim/motor_drive.cc
  sim/physics_config.cc
  sim/terrain.cc
  util/log_limiter.cc
  util/number_text.cc
  util/sample_statistics.cc
  util/rng.cc)
target_include_directories(ribo_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ribo_common PUBLIC Eigen3::Eigen PRIVATE ribo_warnings)

# Finding the project's programs and files beside the running executable (std::filesystem and
# /proc/self/exe): for the tools' shells, so it stays out of the pure core.
add_library(ribo_beside_executable STATIC util/beside_executable.cc)
target_link_libraries(ribo_beside_executable PUBLIC ribo_common PRIVATE ribo_warnings)

# Schema messages <-> structs, and reading messages from text.
add_library(ribo_common_proto STATIC
  proto/convert.cc
  proto/genome_wire.cc
  proto/message_io.cc
  proto/unknown_fields.cc
  proto/text_locator.cc)
target_link_libraries(ribo_common_proto PUBLIC ribo_common ribo_proto PRIVATE ribo_warnings)

# Command-line glue shared by the tools.
add_library(ribo_common_cli STATIC cli/exit_status.cc cli/message_options.cc cli/progress_bar.cc
            cli/stop_signal.cc)
target_link_libraries(ribo_common_cli PUBLIC ribo_common_proto CLI11::CLI11 PRIVATE ribo_warnings)

# The protocol's framing, shared by master and worker (bytes <-> envelopes; no sockets).
add_library(ribo_envelope STATIC net/envelope.cc)
target_link_libraries(ribo_envelope PUBLIC ribo_common ribo_proto PRIVATE ribo_warnings)

# Which endpoints a program may listen on without keys (the master's --bind, --metrics-bind).
add_library(ribo_endpoint_policy STATIC net/endpoint_policy.cc)
target_link_libraries(ribo_endpoint_policy PUBLIC ribo_common PRIVATE ribo_warnings)

# CURVE key files, key pairs and allow-lists (over libzmq's Z85 and CURVE functions).
add_library(ribo_curve STATIC net/curve_keys.cc)
target_link_libraries(ribo_curve PUBLIC ribo_common PRIVATE cppzmq ribo_warnings)

# Starting and waiting for child processes (fork/exec).
add_library(ribo_child_process STATIC ops/child_process.cc)
target_link_libraries(ribo_child_process PUBLIC ribo_common PRIVATE ribo_warnings)

# Metrics and health over HTTP, for the master and the worker (--metrics-bind).
add_library(ribo_status_server STATIC ops/status_server.cc)
target_link_libraries(ribo_status_server PUBLIC ribo_common prometheus-cpp::core
                      PRIVATE civetweb::civetweb-cpp ribo_warnings)
