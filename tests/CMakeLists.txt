find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per part: tests/<part>/*.cpp -> test_<part>, linked to
# granlift_<part> only. Tests that run the granlift binary live in tests/cli
# and find it through GRANLIFT_BINARY.
file(GLOB parts LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(part ${parts})
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${part})
    continue()
  endif()
  if(NOT GRANLIFT_FLUID AND part STREQUAL "fluid")
    continue()
  endif()
  if(part STREQUAL "parallel")
    continue()  # below: run under mpirun
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/*.cpp)
  if(srcs)
    add_executable(test_${part} ${srcs})
    target_link_libraries(test_${part} PRIVATE granlift_${part} GTest::gtest GTest::gtest_main)
    target_compile_definitions(test_${part} PRIVATE
      GRANLIFT_BINARY="$<TARGET_FILE:granlift>"
      GRANLIFT_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(part STREQUAL "cli")
      # Command-line tests run the real binary.
      add_dependencies(test_cli granlift)
      if(GRANLIFT_MPI)
        target_compile_definitions(test_cli PRIVATE GRANLIFT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
      endif()
    endif()
    gtest_discover_tests(test_${part} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${part})
  endif()
endforeach()
# A study on a real one-node Slurm: `granlift sweep --prepare`, sbatch, scancel,
# gather (tests/study/slurm_study_test.sh). Opt-in with GRANLIFT_SLURM_TEST=1
# (root, slurm-wlm, munge; it starts daemons); skipped otherwise.
foreach(mode submit resubmit)
  add_test(NAME slurm_study_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study/slurm_study_test.sh $<TARGET_FILE:granlift> ${mode})
  set_tests_properties(slurm_study_${mode} PROPERTIES SKIP_RETURN_CODE 77 RESOURCE_LOCK slurm
                       LABELS study TIMEOUT 600)
endforeach()

# The MPI tests: one executable with its own main (MPI around GoogleTest),
# run by mpirun with 1 to 4 ranks on any machine (--oversubscribe: more
# ranks than cores; --bind-to none: ranks share cores). As root Open MPI
# needs the two OMPI_ALLOW_RUN_AS_ROOT variables; on a machine shared with
# other jobs a rank waiting for another must yield its core
# (mpi_yield_when_idle: without it 2 ranks ran 10x slower than 1 here).
if(GRANLIFT_MPI)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/parallel/*.cpp)
  add_executable(test_parallel ${srcs})
  target_link_libraries(test_parallel PRIVATE granlift_parallel GTest::gtest)
  set(GRANLIFT_MPIRUN ${MPIEXEC_EXECUTABLE} --oversubscribe --bind-to none)
  set(GRANLIFT_MPI_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
      OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_mpi_yield_when_idle=1 OMP_NUM_THREADS=1
      OMP_WAIT_POLICY=passive)
  foreach(ranks 1 2 3 4)
    add_test(NAME parallel.domain.ranks_${ranks}
             COMMAND ${GRANLIFT_MPIRUN} ${MPIEXEC_NUMPROC_FLAG} ${ranks} $<TARGET_FILE:test_parallel>)
    set_tests_properties(parallel.domain.ranks_${ranks} PROPERTIES
      ENVIRONMENT "${GRANLIFT_MPI_ENV}" LABELS parallel PROCESSORS ${ranks} TIMEOUT 900)
  endforeach()
endif()

# The python tests (tests/python, pytest from Debian's python3-pytest): the
# CSV rule on real runs, the python module, the install tree and the
# notebook. They run the built binary and import the built module
# (build/python) and the source tree's granlift_figures.
if(GRANLIFT_PYTHON)
  set(GRANLIFT_PYTEST_ENV
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/python"
      "GRANLIFT_BINARY=$<TARGET_FILE:granlift>"
      "GRANLIFT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "GRANLIFT_BUILD_DIR=${PROJECT_BINARY_DIR}"
      "OMP_WAIT_POLICY=passive"
      "MPLBACKEND=Agg")
  file(GLOB pytests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(t ${pytests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${GRANLIFT_PYTEST_ENV}"
                         LABELS python TIMEOUT 900)
  endforeach()
endif()

# Each contact-sweep kernel keeps its code to itself (tests/contact/kernel_symbols.cmake).
get_property(kernels GLOBAL PROPERTY GRANLIFT_KERNELS)
foreach(k IN LISTS kernels)
  string(REPLACE "granlift_kernel_" "" ns "${k}")
  add_test(NAME kernel_symbols_${ns}
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DNAMESPACE=${ns}
                   "-DOBJECTS=$<TARGET_OBJECTS:${k}>" -P ${CMAKE_CURRENT_SOURCE_DIR}/contact/kernel_symbols.cmake)
  set_tests_properties(kernel_symbols_${ns} PROPERTIES LABELS contact)
endforeach()
