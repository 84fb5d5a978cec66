# worker/: the ODE simulation core, the job seam, and the ribo-worker tool.

# The simulation core: a pure function of a request; links ODE, no sockets, protobuf or logging.
add_library(ribo_sim STATIC
  sim/body_plan.cc
  sim/broad_phase.cc
  sim/contact_rule.cc
  sim/contacts.cc
  sim/evaluate.cc
  sim/ode_robot.cc
  sim/ode_scene.cc
  sim/ode_terrain.cc
  sim/simulate.cc)
target_link_libraries(ribo_sim PUBLIC ribo_common PkgConfig::ODE PRIVATE ribo_warnings)

# Job messages to evaluations and back.
add_library(ribo_worker_job STATIC job/evaluate_job.cc)
target_link_libraries(ribo_worker_job PUBLIC ribo_sim ribo_common_proto PRIVATE ribo_warnings)

# The worker's protocol as a pure state machine (bytes and time in, actions out).
add_library(ribo_worker_session STATIC serve/session.cc)
target_link_libraries(ribo_worker_session PUBLIC ribo_envelope PRIVATE ribo_warnings)

# The socket loop around it: connect, jobs to the evaluator thread, results out, reconnection.
add_library(ribo_worker_serve STATIC serve/evaluator_thread.cc serve/serve.cc
            serve/worker_metrics.cc)
target_link_libraries(ribo_worker_serve PUBLIC ribo_worker_job ribo_worker_session ribo_envelope ribo_curve
  ribo_status_server ribo_endpoint_policy cppzmq spdlog::spdlog
  PRIVATE ribo_warnings)

# Recording a simulation's poses for replays (ribo.v1.Trajectory).
add_library(ribo_worker_replay STATIC replay/trajectory_recorder.cc)
target_link_libraries(ribo_worker_replay PUBLIC ribo_sim ribo_proto PRIVATE ribo_warnings)

# Replays as videos: a software raster of the report's 3D scene (pure), and ffmpeg fed frames.
add_library(ribo_video STATIC video/raster.cc video/camera.cc video/replay_scene.cc
  video/render_video.cc video/video_file.cc)
target_link_libraries(ribo_video PUBLIC ribo_common ribo_proto Eigen3::Eigen
  PRIVATE ribo_child_process ribo_warnings)

# Folded robots as triangle meshes (STL, OBJ); pure, bytes in memory.
add_library(ribo_export STATIC export/mesh.cc export/print_sequence.cc)
target_link_libraries(ribo_export PUBLIC ribo_sim PRIVATE ribo_warnings)

add_executable(ribo-worker main.cc cli/export_command.cc cli/lines_command.cc cli/replay_command.cc
  cli/robot_options.cc cli/serve_command.cc cli/write_output.cc)
target_link_libraries(ribo-worker PRIVATE ribo_worker_serve ribo_worker_replay ribo_video ribo_export
  ribo_common_cli ribo_warnings)
target_compile_definitions(ribo-worker PRIVATE RIBO_VERSION="${PROJECT_VERSION}")
