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

option(GRANLIFT_NATIVE "Tune for the build machine (-march=native); OFF for a portable binary" ON)
option(GRANLIFT_TESTS "Build the GoogleTest suite" ON)
option(GRANLIFT_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(GRANLIFT_FLUID "Build the Navier-Stokes fluid solver (needs UMFPACK)" ON)
# MPI domain decomposition (`mpirun -np N granlift run`, docs/parallel.md):
# on when an MPI is found; OFF builds the single-process engine alone.
find_package(MPI COMPONENTS CXX QUIET)
option(GRANLIFT_MPI "Build the MPI domain decomposition (needs MPI, e.g. Debian's Open MPI)" ${MPI_CXX_FOUND})
if(GRANLIFT_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "GRANLIFT_MPI is ON but no MPI was found: install libopenmpi-dev or pass -DGRANLIFT_MPI=OFF")
endif()

set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
if(GRANLIFT_NATIVE)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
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
