cmake_minimum_required(VERSION 3.22)
project(granlift VERSION 0.1.0 LANGUAGES CXX)

# Release by default: a DEM engine built without optimisation is ~10x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Portable by default: the program is built for GRANLIFT_BASELINE_ARCH and
# its hot kernel also for wider instruction sets, chosen when it starts
# (src/contact/pair_sweep.hpp). GRANLIFT_NATIVE builds everything, the
# kernel included, for the build machine alone.
option(GRANLIFT_NATIVE "Build for the build machine only (-march=native, one kernel)" OFF)
set(GRANLIFT_BASELINE_ARCH "x86-64-v2" CACHE STRING
    "x86-64: the -march of the portable build (the kernel adds x86-64-v3 and -v4)")
option(GRANLIFT_TESTS "Build the GoogleTest suite" ON)
option(GRANLIFT_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(GRANLIFT_FLUID "Build the Navier-Stokes fluid solver (needs UMFPACK)" ON)

set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(GRANLIFT_X86_64 OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(GRANLIFT_X86_64 ON)
endif()
if(GRANLIFT_NATIVE)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
  set(GRANLIFT_GENERIC_ISA "native")
elseif(GRANLIFT_X86_64 AND GRANLIFT_BASELINE_ARCH)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=${GRANLIFT_BASELINE_ARCH}>)
  set(GRANLIFT_GENERIC_ISA "${GRANLIFT_BASELINE_ARCH}")
else()
  set(GRANLIFT_GENERIC_ISA "${CMAKE_SYSTEM_PROCESSOR}")
endif()
# No -ffast-math: the fast kernels are held to the reference to round-off.
add_compile_options(-Wall -Wextra -fno-math-errno)

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)

add_definitions(-DGRANLIFT_VERSION="${PROJECT_VERSION}")
add_definitions(-DGRANLIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(src)

add_executable(granlift src/cli/main.cpp)
target_link_libraries(granlift PRIVATE granlift_cli)

if(GRANLIFT_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRANLIFT_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
