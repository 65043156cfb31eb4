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
# MPI domain decomposition (`mpirun -np N granlift run`, docs/parallel.md):
# on when an MPI is found; OFF builds the single-process engine alone.
find_package(MPI COMPONENTS CXX QUIET)
option(GRANLIFT_MPI "Build the MPI domain decomposition (needs MPI, e.g. Debian's Open MPI)" ${MPI_CXX_FOUND})
if(GRANLIFT_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "GRANLIFT_MPI is ON but no MPI was found: install libopenmpi-dev or pass -DGRANLIFT_MPI=OFF")
endif()
option(GRANLIFT_PYTHON "Build the python module granlift (needs pybind11-dev)" ON)
# Where the python packages go under the install prefix (Debian's layout:
# on sys.path for /usr); the installed binary finds granlift_figures there.
set(GRANLIFT_INSTALL_PYTHONDIR "lib/python3/dist-packages" CACHE STRING
    "python package folder, relative to the install prefix")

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
add_definitions(-DGRANLIFT_INSTALL_PYTHONDIR="${GRANLIFT_INSTALL_PYTHONDIR}")

# The python module links the engine's static libraries into a shared
# object, so they are position-independent; -fno-semantic-interposition
# keeps the inlining (and so the arithmetic) of the non-PIC build.
if(GRANLIFT_PYTHON)
  # Debian's interpreter (it has python3-numpy), not a pyenv shim on PATH.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "python3 for the module and its tests")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(NOT pybind11_FOUND OR NOT Python3_FOUND)
    message(STATUS "granlift: no pybind11 or python3 development files: python module not built "
                   "(apt-get install pybind11-dev python3-dev)")
    set(GRANLIFT_PYTHON OFF)
  else()
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-semantic-interposition>)
  endif()
endif()

add_subdirectory(src)

add_executable(granlift src/cli/main.cpp)
target_link_libraries(granlift PRIVATE granlift_cli)
if(GRANLIFT_PYTHON)
  add_subdirectory(src/python_module)
endif()
include(cmake/install.cmake)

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
