# The python module granlift: the C++ extension granlift._granlift (these
# sources) beside the pure-python part of the package (python/granlift),
# assembled in build/python/granlift so that tests import the built module
# with PYTHONPATH=build/python.
pybind11_add_module(_granlift NO_EXTRAS module.cpp case_binding.cpp simulation_binding.cpp
                    analysis_binding.cpp)
target_link_libraries(_granlift PRIVATE granlift_cell granlift_study granlift_stats
                      granlift_theory granlift_io)
if(GRANLIFT_FLUID)
  target_link_libraries(_granlift PRIVATE granlift_fluid)
  target_compile_definitions(_granlift PRIVATE GRANLIFT_HAVE_FLUID=1)
endif()
set(GRANLIFT_PY_BUILD_DIR ${PROJECT_BINARY_DIR}/python/granlift)
set_target_properties(_granlift PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRANLIFT_PY_BUILD_DIR})
file(GLOB granlift_py CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/granlift/*.py)
add_custom_command(TARGET _granlift POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${granlift_py} ${GRANLIFT_PY_BUILD_DIR}
  COMMENT "granlift python package in ${GRANLIFT_PY_BUILD_DIR}")
install(TARGETS _granlift LIBRARY DESTINATION ${GRANLIFT_INSTALL_PYTHONDIR}/granlift)
install(FILES ${granlift_py} DESTINATION ${GRANLIFT_INSTALL_PYTHONDIR}/granlift)
