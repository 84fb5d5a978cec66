# Tests of deploy/: Slurm for real on a one-node cluster started by the test, the container
# images and the Kubernetes manifests run with podman, the files for containers, Kubernetes and
# systemd parsed and checked against the binaries' options and the Kubernetes schema, and the
# Debian package installed into a scratch root and run.
add_test(NAME sweep_cost_tool
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cost_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep_cost_tool PROPERTIES LABELS multiprocess TIMEOUT 60)
# Needs python3-scipy (deploy/debian-packages.txt).
add_test(NAME held_travel_tool
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/held_travel_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(held_travel_tool PROPERTIES LABELS multiprocess TIMEOUT 60)
add_test(NAME search_summary_tool
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/search_summary_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(search_summary_tool PROPERTIES LABELS multiprocess TIMEOUT 60)
# The manifests against the Kubernetes API's schema (npm packages into the build tree).
add_test(NAME k8s_schema
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/k8s_schema_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(k8s_schema PROPERTIES LABELS multiprocess TIMEOUT 180)

# The rest run ribo-master: not in a worker-only build (RIBO_BUILD_MASTER=OFF).
if(NOT RIBO_BUILD_MASTER)
  return()
endif()
add_test(NAME slurm_sweep
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh ${PROJECT_BINARY_DIR})
# Alone: it starts daemons and sweeps of its own, and times them.
set_tests_properties(slurm_sweep PROPERTIES LABELS "multiprocess;slurm" TIMEOUT 600 RUN_SERIAL TRUE)
# Needs python3-yaml (deploy/debian-packages.txt); Debian's python3, not one on a user's PATH.
add_test(NAME deploy_files
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy_files_test.py
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(deploy_files PROPERTIES LABELS multiprocess TIMEOUT 120)
# The images built and run with podman, and the manifests through podman kube play (root;
# skipped where podman cannot run a container). A cold build takes most of its time; podman's
# layer cache keeps the next run short. Alone, as it builds and times.
add_test(NAME containers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/container_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(containers PROPERTIES LABELS "multiprocess;container" TIMEOUT 2400
  RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
# The master's metrics scraped by a real Prometheus server, promtool's check, and /healthz
# against kill -STOP (loopback only).
add_test(NAME metrics_prometheus
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/metrics_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(metrics_prometheus PROPERTIES LABELS multiprocess TIMEOUT 300)
# Network faults between a master and two workers in network namespaces (root; skipped without).
add_test(NAME netns_faults
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(netns_faults PROPERTIES LABELS multiprocess TIMEOUT 300 SKIP_RETURN_CODE 77)
# The .deb that cpack makes from this build's install rules, unpacked into a scratch root: its
# Depends, and the installed programs run (a tiny sweep and its report). Skipped without cpack or
# dpkg-deb; not for sanitizer builds, whose programs link the sanitizers' runtimes.
if(NOT RIBO_SANITIZE)
  add_test(NAME deb_package
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR}
            ${CMAKE_CPACK_COMMAND})
  set_tests_properties(deb_package PROPERTIES LABELS multiprocess TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
