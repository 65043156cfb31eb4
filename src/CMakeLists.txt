# Each folder of src/ is one part of the physics and one library,
# granlift_<part>, with its dependencies named here. A part's tests link only
# that part, so a part can be built and tested alone.
function(granlift_part name)
  cmake_parse_arguments(P "" "" "DEPS;INCLUDES" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  list(FILTER srcs EXCLUDE REGEX "/cli/main\\.cpp$")
  if(srcs)
    add_library(granlift_${name} STATIC ${srcs})
    target_include_directories(granlift_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                               ${P_INCLUDES})
    target_link_libraries(granlift_${name} PUBLIC ${P_DEPS} OpenMP::OpenMP_CXX fmt::fmt
                          nlohmann_json::nlohmann_json)
  else()
    add_library(granlift_${name} INTERFACE)
    target_include_directories(granlift_${name} INTERFACE
                               $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> ${P_INCLUDES})
    target_link_libraries(granlift_${name} INTERFACE ${P_DEPS} OpenMP::OpenMP_CXX fmt::fmt
                          nlohmann_json::nlohmann_json)
  endif()
endfunction()

granlift_part(core)
granlift_part(stats)
granlift_part(theory)
granlift_part(contact DEPS granlift_core granlift_neighbor)
# The bulk pair sweep and the fused finish (src/contact/kernels/pair_sweep.cpp),
# once per instruction set: "generic" with the build's flags, and in a portable x86-64
# build also "avx2" (x86-64-v3) and "avx512" (x86-64-v4); the program takes
# the widest the CPU runs (contact/pair_sweep.hpp). -fno-trapping-math lets
# GCC evaluate both sides of the law's branches and select (no trap is
# enabled, so no result changes): without it the law vectorises only where
# AVX-512 masks can guard the branches, and runs scalar on AVX2.
# In the portable build -ffp-contract=off: no fused multiply-adds, which the
# baseline lacks, so that every kernel rounds as the baseline code and the
# reference do (the same bits on every CPU; docs/engine.md). GCC 12
# tunes unknown AMD CPUs (Zen 4/5) as znver3 and then uses AVX-512 gather
# instructions, which measured slower here than element loads
# (docs/engine.md): GRANLIFT_NO_GATHER turns them off.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mtune-ctrl=^use_gather,^use_gather_2parts,^use_gather_4parts"
                        GRANLIFT_CXX_NO_GATHER)
option(GRANLIFT_NO_GATHER "Build the contact kernel without gather instructions" ON)
# -fopenmp-simd: the kernels' copy of the fused finish (integrate/advance.hpp)
# is an `omp simd` loop; the kernels use no OpenMP runtime.
set(kernel_flags -fno-trapping-math -fopenmp-simd)
if(NOT GRANLIFT_NATIVE)
  list(APPEND kernel_flags -ffp-contract=off)
endif()
if(GRANLIFT_NO_GATHER AND GRANLIFT_CXX_NO_GATHER)
  list(APPEND kernel_flags "-mtune-ctrl=^use_gather,^use_gather_2parts,^use_gather_4parts")
endif()
function(granlift_kernel ns)
  add_library(granlift_kernel_${ns} OBJECT contact/kernels/pair_sweep.cpp)
  target_include_directories(granlift_kernel_${ns} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(granlift_kernel_${ns} PRIVATE GRANLIFT_KERNEL_NS=${ns})
  target_compile_options(granlift_kernel_${ns} PRIVATE ${kernel_flags} ${ARGN})
  target_sources(granlift_contact PRIVATE $<TARGET_OBJECTS:granlift_kernel_${ns}>)
  set_property(GLOBAL APPEND PROPERTY GRANLIFT_KERNELS granlift_kernel_${ns})
endfunction()
granlift_kernel(generic)
target_compile_definitions(granlift_contact PRIVATE
                           GRANLIFT_KERNEL_GENERIC_ISA="${GRANLIFT_GENERIC_ISA}")
check_cxx_compiler_flag("-march=x86-64-v4" GRANLIFT_CXX_X86_64_V4)
if(GRANLIFT_X86_64 AND NOT GRANLIFT_NATIVE AND GRANLIFT_CXX_X86_64_V4)
  granlift_kernel(avx2 -march=x86-64-v3)
  granlift_kernel(avx512 -march=x86-64-v4)
  target_compile_definitions(granlift_contact PRIVATE GRANLIFT_KERNEL_AVX2 GRANLIFT_KERNEL_AVX512)
endif()
granlift_part(neighbor DEPS granlift_core)
granlift_part(integrate DEPS granlift_core granlift_contact granlift_neighbor)
granlift_part(control DEPS granlift_core)
granlift_part(io DEPS ZLIB::ZLIB granlift_theory granlift_core tomlplusplus::tomlplusplus)
include(${PROJECT_SOURCE_DIR}/cmake/provenance.cmake)  # build_info.cpp into granlift_io
granlift_part(measure DEPS granlift_core granlift_stats granlift_contact granlift_neighbor granlift_io)
granlift_part(cell DEPS ZLIB::ZLIB granlift_core granlift_contact granlift_neighbor granlift_integrate
              granlift_control granlift_measure granlift_io granlift_stats granlift_theory)
granlift_part(study DEPS granlift_io granlift_stats granlift_theory)
granlift_part(report DEPS granlift_study granlift_theory granlift_io)
if(GRANLIFT_FLUID)
  find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
  find_library(UMFPACK_LIBRARY umfpack REQUIRED)
  find_library(AMD_LIBRARY amd REQUIRED)
  find_library(SSCONFIG_LIBRARY suitesparseconfig REQUIRED)
  granlift_part(fluid DEPS granlift_theory granlift_io ${UMFPACK_LIBRARY} ${AMD_LIBRARY}
                ${SSCONFIG_LIBRARY} INCLUDES ${UMFPACK_INCLUDE_DIR})
  set(GRANLIFT_FLUID_LIB granlift_fluid)
endif()
if(GRANLIFT_MPI)
  granlift_part(parallel DEPS granlift_core granlift_contact granlift_neighbor granlift_integrate
                MPI::MPI_CXX)
  set(GRANLIFT_PARALLEL_LIB granlift_parallel)
endif()
granlift_part(cli DEPS granlift_core granlift_contact granlift_neighbor granlift_integrate
              granlift_control granlift_io granlift_measure granlift_cell granlift_stats
              granlift_theory granlift_study granlift_report ${GRANLIFT_FLUID_LIB} ${GRANLIFT_PARALLEL_LIB}
              CLI11::CLI11)
if(GRANLIFT_FLUID)
  target_compile_definitions(granlift_cli PUBLIC GRANLIFT_HAVE_FLUID=1)
endif()
if(GRANLIFT_MPI)
  target_compile_definitions(granlift_cli PUBLIC GRANLIFT_HAVE_MPI=1)
endif()
