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
# Each contact-sweep kernel keeps its code to itself (tests/contact/kernel_symbols.cmake).
get_property(kernels GLOBAL PROPERTY GRANLIFT_KERNELS)
foreach(k IN LISTS kernels)
  string(REPLACE "granlift_kernel_" "" ns "${k}")
  add_test(NAME kernel_symbols_${ns}
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DNAMESPACE=${ns}
                   "-DOBJECTS=$<TARGET_OBJECTS:${k}>" -P ${CMAKE_CURRENT_SOURCE_DIR}/contact/kernel_symbols.cmake)
  set_tests_properties(kernel_symbols_${ns} PROPERTIES LABELS contact)
endforeach()
