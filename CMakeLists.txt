# ribo: ribbon robots folded by CPPN-NEAT, simulated in ODE, evaluated by distributed workers.
cmake_minimum_required(VERSION 3.25)
project(ribo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(RIBO_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
set(RIBO_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address;undefined")
option(RIBO_BUILD_TESTS "Build the test suite" ON)
option(RIBO_BUILD_BENCHMARKS "Build the benchmarks" ON)
# OFF for cluster nodes: ribo-worker alone, without master/ and its report viewer (no nodejs/npm).
option(RIBO_BUILD_MASTER "Build ribo-master and its report viewer (needs nodejs and npm)" ON)
option(RIBO_FUZZ "Build the libFuzzer targets (clang; see tests/fuzz/run.sh)" OFF)

find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(cppzmq CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# The master allocates and frees small objects at a high rate (NEAT's genomes, protobuf arenas,
# the dispatcher's maps); gperftools' tcmalloc does that with a fifth fewer instructions per job
# than glibc (docs/performance.md). Sanitizers bring their own allocator, so not with them.
if(NOT RIBO_SANITIZE AND RIBO_BUILD_MASTER)
  pkg_check_modules(TCMALLOC REQUIRED IMPORTED_TARGET libtcmalloc_minimal)
endif()
# Metrics and health over HTTP (common/ops/status_server.h): prometheus-cpp's registry and
# text format, served by civetweb, the server prometheus-cpp itself embeds.
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(civetweb CONFIG REQUIRED)
# The sweep database (DIR/results.sqlite; master/sweep/sweep_database.h).
if(RIBO_BUILD_MASTER)
  find_package(SQLite3 REQUIRED)
endif()

# Warnings and sanitizers are attached per target through this interface library.
add_library(ribo_warnings INTERFACE)
target_compile_options(ribo_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wimplicit-fallthrough
  $<$<BOOL:${RIBO_WERROR}>:-Werror>)
if(RIBO_SANITIZE)
  string(REPLACE ";" "," _ribo_sanitizers "${RIBO_SANITIZE}")
  target_compile_options(ribo_warnings INTERFACE -fsanitize=${_ribo_sanitizers} -fno-omit-frame-pointer)
  target_link_options(ribo_warnings INTERFACE -fsanitize=${_ribo_sanitizers})
endif()

add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(worker)
if(RIBO_BUILD_MASTER)
  add_subdirectory(master)
elseif(RIBO_FUZZ)
  message(FATAL_ERROR "RIBO_FUZZ needs RIBO_BUILD_MASTER=ON (the sweep fuzzer links the master's code)")
endif()

if(RIBO_BUILD_TESTS)
  enable_testing()
  # Here, not in tests/: bench/ has a test too, and GoogleTest's test discovery needs its
  # module included in (or above) every directory that discovers tests.
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(RIBO_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
# After tests/: the benchmarks' own test uses its ribo_add_test.
if(RIBO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Installing: the programs to bin/; what ribo-master reads (report-viewer.js, the claims file) and
# the sweep files to share/ribo, where it looks after beside itself (write_report.cc).
include(GNUInstallDirs)
install(TARGETS ribo-worker RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(RIBO_BUILD_MASTER)
  install(TARGETS ribo-master RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${PROJECT_BINARY_DIR}/master/report-viewer.js
    DESTINATION ${CMAKE_INSTALL_DATADIR}/ribo)
  install(FILES deploy/claims/ribosomal-robots.txtpb DESTINATION ${CMAKE_INSTALL_DATADIR}/ribo/claims)
  install(DIRECTORY deploy/sweeps/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ribo/sweeps
    FILES_MATCHING PATTERN "*.txtpb")
endif()
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The Debian package (cpack in the build tree; tests/deploy/package_test.sh): what is installed
# above, under /usr. Depends: the packages of the libraries the programs link (readelf -d; the
# runtime image in deploy/container/Dockerfile installs the same), at the versions dpkg-shlibdeps
# gives on Debian 12. A build without the master is a package of ribo-worker alone.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ribo)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "The ribo authors")
set(CPACK_PACKAGE_CONTACT "The ribo authors")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "ribbon robots folded by CPPN-NEAT, simulated in ODE, evaluated by distributed workers")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "The ribo authors")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(ribo_deb_depends "libc6 (>= 2.35)" "libstdc++6 (>= 12)" "libgcc-s1 (>= 3.0)"
  "libzmq5 (>= 4.2.0)" "libprotobuf32 (>= 3.21.12)" "libspdlog1.10" "libfmt9 (>= 9.1.0+ds1)"
  "libode8 (>= 2:0.16.2)" "libprometheus-cpp-core1.0 (>= 1.0.1)" "libcivetweb1 (>= 1.15)")
# The description's lines go under the summary, which cpack puts first.
if(RIBO_BUILD_MASTER)
  set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "ribo-master runs sweeps of CPPN-NEAT over ribbon robots and
writes their reports; ribo-worker evaluates the robots in the Open Dynamics Engine
for a master here or elsewhere. Sweep files are in /usr/share/ribo/sweeps.")
  if(TARGET PkgConfig::TCMALLOC)
    list(APPEND ribo_deb_depends "libtcmalloc-minimal4 (>= 2.10)")
  endif()
  list(APPEND ribo_deb_depends "libsqlite3-0 (>= 3.40.1)")  # The sweep database.
  # `ribo-master report` draws its figures with gnuplot; workers do without.
  # `ribo-master report --videos` and `ribo-worker replay --video` encode with ffmpeg.
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox, ffmpeg")
else()
  set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "ribo-worker alone (built with RIBO_BUILD_MASTER=OFF), for
cluster nodes: it evaluates robots in the Open Dynamics Engine for a ribo-master.")
endif()
list(JOIN ribo_deb_depends ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
# Stripped programs; the build tree keeps their debug information.
set(CPACK_STRIP_FILES ON)
set(CPACK_SOURCE_GENERATOR TGZ)
set(CPACK_SOURCE_IGNORE_FILES "/[.]git/" "/build[^/]*/" "/out/" "/[.]cache/" "/node_modules/")
include(CPack)
