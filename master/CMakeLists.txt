# master/: CPPN-NEAT as a pure core over an evaluation seam, then the sweep dispatcher and CLI.

# The NEAT core: pure code over the evaluation seam; no sockets, files, logging or clocks.
add_library(ribo_neat STATIC
  neat/crossover.cc
  neat/in_process.cc
  neat/innovation.cc
  neat/map_elites.cc
  neat/mutation.cc
  neat/neat.cc
  neat/neat_config.cc
  neat/novelty.cc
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
  sweep/assess_outcome.cc
  sweep/cache_key.cc
  sweep/outcome_cache.cc
  sweep/parallel_for.cc
  sweep/rescore_plan.cc
  sweep/result_check.cc
  sweep/run_driver.cc
  sweep/sweep_core.cc
  sweep/sweep_history.cc
  sweep/sweep_plan.cc
  sweep/sweep_progress.cc
  sweep/sweep_summary.cc)
target_link_libraries(ribo_sweep_core PUBLIC ribo_neat_proto ribo_common_proto ribo_envelope
  PRIVATE ribo_warnings)

# The master's protocol as a pure state machine (bytes and time in, actions out), with the
# rules of verification and quarantine.
add_library(ribo_dispatcher_core STATIC
  cluster/dispatcher_core.cc
  cluster/verification.cc)
target_link_libraries(ribo_dispatcher_core PUBLIC ribo_envelope PRIVATE ribo_warnings)

# The live dashboard's page, built into ribo-master from sweep/dashboard.html.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/sweep/dashboard.html RIBO_DASHBOARD_HTML)
configure_file(sweep/dashboard_page.cc.in ${CMAKE_CURRENT_BINARY_DIR}/dashboard_page.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS sweep/dashboard.html)

# The shells: the dispatcher socket, local workers, the sweep directory, the main loop.
add_library(ribo_sweep STATIC
  ${CMAKE_CURRENT_BINARY_DIR}/dashboard_page.cc
  cluster/dispatcher.cc
  cluster/local_workers.cc
  cluster/zap_handler.cc
  sweep/progress_line.cc
  sweep/run_rescore.cc
  sweep/run_sweep.cc
  sweep/sweep_database.cc
  sweep/sweep_metrics.cc
  sweep/worker_service.cc
  sweep/sweep_dir.cc)
target_link_libraries(ribo_sweep PUBLIC ribo_sweep_core ribo_dispatcher_core ribo_envelope ribo_curve
  ribo_status_server ribo_endpoint_policy cppzmq spdlog::spdlog
  PRIVATE ribo_beside_executable ribo_child_process ribo_warnings SQLite::SQLite3)

# The report of a sweep: its numbers (pure), figures as gnuplot scripts (pure), the page (pure),
# and the shell that writes them and runs gnuplot and ribo-worker replay.
add_library(ribo_report_core STATIC
  report/claims.cc
  report/claims_file.cc
  report/figures.cc
  report/joined_sweeps.cc
  report/physics_checks.cc
  report/report_data.cc
  report/report_page.cc
  report/statistics.cc)
target_link_libraries(ribo_report_core PUBLIC ribo_sweep_core PRIVATE ribo_warnings)
add_library(ribo_report STATIC report/write_report.cc)
target_link_libraries(ribo_report PUBLIC ribo_report_core ribo_sweep
  PRIVATE ribo_beside_executable ribo_child_process ribo_warnings)

# The report's 3D viewer: report/web/viewer.js and three.js bundled by esbuild into
# report-viewer.js beside ribo-master, which inlines it into the page. The npm packages are
# pinned by report/web/package-lock.json and installed into the build tree.
find_program(RIBO_NPM npm REQUIRED)
set(ribo_web_src ${CMAKE_CURRENT_SOURCE_DIR}/report/web)
set(ribo_web ${CMAKE_CURRENT_BINARY_DIR}/report-web)
add_custom_command(
  OUTPUT ${ribo_web}/node_modules/.package-lock.json
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ribo_web}
  COMMAND ${CMAKE_COMMAND} -E copy ${ribo_web_src}/package.json ${ribo_web_src}/package-lock.json
    ${ribo_web}
  COMMAND ${RIBO_NPM} ci --no-audit --no-fund --loglevel=error --prefix ${ribo_web}
  DEPENDS ${ribo_web_src}/package.json ${ribo_web_src}/package-lock.json
  COMMENT "npm packages of the report viewer")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report-viewer.js
  COMMAND ${CMAKE_COMMAND} -E copy ${ribo_web_src}/viewer.js ${ribo_web}/viewer.js
  COMMAND ${ribo_web}/node_modules/.bin/esbuild ${ribo_web}/viewer.js --bundle --minify
    --format=iife --target=es2020 --log-level=warning
    --outfile=${CMAKE_CURRENT_BINARY_DIR}/report-viewer.js
  DEPENDS ${ribo_web_src}/viewer.js ${ribo_web}/node_modules/.package-lock.json
  COMMENT "Bundling the report viewer")
add_custom_target(report_viewer ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/report-viewer.js)

# The paper's claims, which the report checks by default, beside ribo-master.
configure_file(${PROJECT_SOURCE_DIR}/deploy/claims/ribosomal-robots.txtpb
  ${CMAKE_CURRENT_BINARY_DIR}/claims/ribosomal-robots.txtpb COPYONLY)

add_executable(ribo-master main.cc cli/export_command.cc cli/keygen_command.cc cli/report_command.cc
  cli/status_command.cc cli/sweep_commands.cc cli/trials_command.cc)
target_link_libraries(ribo-master PRIVATE ribo_sweep ribo_report ribo_domains ribo_neat_proto
  ribo_common_cli ribo_warnings)
add_dependencies(ribo-master report_viewer)
target_compile_definitions(ribo-master PRIVATE RIBO_VERSION="${PROJECT_VERSION}")
if(TARGET PkgConfig::TCMALLOC)
  target_link_libraries(ribo-master PRIVATE PkgConfig::TCMALLOC)
endif()
