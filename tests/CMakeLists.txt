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
# A study on a real one-node Slurm: `granlift sweep --prepare`, sbatch, scancel,
# gather (tests/study/slurm_study_test.sh). Opt-in with GRANLIFT_SLURM_TEST=1
# (root, slurm-wlm, munge; it starts daemons); skipped otherwise.
foreach(mode submit resubmit)
  add_test(NAME slurm_study_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study/slurm_study_test.sh $<TARGET_FILE:granlift> ${mode})
  set_tests_properties(slurm_study_${mode} PROPERTIES SKIP_RETURN_CODE 77 RESOURCE_LOCK slurm
                       LABELS study TIMEOUT 600)
endforeach()
