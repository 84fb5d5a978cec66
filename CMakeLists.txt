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
if(NOT RIBO_SANITIZE)
  pkg_check_modules(TCMALLOC REQUIRED IMPORTED_TARGET libtcmalloc_minimal)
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
add_subdirectory(master)

if(RIBO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RIBO_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
