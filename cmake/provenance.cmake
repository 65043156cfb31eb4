# Provenance of the build (src/io/provenance.hpp): the compiler and its flags
# are fixed at configure time; the git commit and dirty flag are read again
# at every build by cmake/build_info.cmake, which writes build_info.cpp into
# granlift_io.
get_directory_property(_gl_opts DIRECTORY ${PROJECT_SOURCE_DIR} COMPILE_OPTIONS)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _gl_bt)
set(_gl_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_gl_bt}}")
foreach(_o ${_gl_opts})
  string(REGEX REPLACE "^\\$<\\$<COMPILE_LANGUAGE:CXX>:(.*)>$" "\\1" _o "${_o}")
  string(APPEND _gl_flags " ${_o}")
endforeach()
string(APPEND _gl_flags " ${OpenMP_CXX_FLAGS} -std=c++${CMAKE_CXX_STANDARD}")
string(REGEX REPLACE "  +" " " _gl_flags "${_gl_flags}")
string(STRIP "${_gl_flags}" _gl_flags)
set(_gl_compiler "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
foreach(_v _gl_flags _gl_compiler)
  string(REPLACE "\\" "\\\\" ${_v} "${${_v}}")
  string(REPLACE "\"" "\\\"" ${_v} "${${_v}}")
endforeach()
set(_gl_gen ${CMAKE_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${_gl_gen})
file(WRITE ${_gl_gen}/build_info_static.cmake.new
     "set(COMPILER [==[${_gl_compiler}]==])\nset(FLAGS [==[${_gl_flags}]==])\n"
     "set(BUILD_TYPE [==[${CMAKE_BUILD_TYPE}]==])\nset(GRANLIFT_VERSION [==[${PROJECT_VERSION}]==])\n")
configure_file(${_gl_gen}/build_info_static.cmake.new ${_gl_gen}/build_info_static.cmake COPYONLY)
set(_gl_args -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_INFO_STATIC=${_gl_gen}/build_info_static.cmake
    -DTEMPLATE=${PROJECT_SOURCE_DIR}/cmake/build_info.cpp.in -DOUT=${_gl_gen}/build_info.cpp)
execute_process(COMMAND ${CMAKE_COMMAND} ${_gl_args} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake)
add_custom_target(granlift_build_info
  COMMAND ${CMAKE_COMMAND} ${_gl_args} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${_gl_gen}/build_info.cpp
  COMMENT "granlift build info (git commit)" VERBATIM)
target_sources(granlift_io PRIVATE ${_gl_gen}/build_info.cpp)
add_dependencies(granlift_io granlift_build_info)
