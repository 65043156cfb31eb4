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
# The vectorised contact law reads particle data by index. GCC 12 tunes
# unknown AMD CPUs (Zen 4/5) as znver3 and then uses AVX-512 gather
# instructions, which measured slower here than element loads (docs/performance.md).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mtune-ctrl=^use_gather,^use_gather_2parts,^use_gather_4parts"
                        GRANLIFT_CXX_NO_GATHER)
option(GRANLIFT_NO_GATHER "Build the contact kernel without gather instructions" ON)
if(GRANLIFT_NATIVE AND GRANLIFT_NO_GATHER AND GRANLIFT_CXX_NO_GATHER)
  set_source_files_properties(contact/pair_forces.cpp PROPERTIES COMPILE_OPTIONS
    "-mtune-ctrl=^use_gather,^use_gather_2parts,^use_gather_4parts")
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
