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
    endif()
    gtest_discover_tests(test_${part} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${part})
  endif()
endforeach()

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
