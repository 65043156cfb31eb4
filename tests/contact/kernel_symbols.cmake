# The objects of a contact-sweep kernel built for a wider instruction set
# (src/contact/kernels/pair_sweep.cpp) must not define a function the rest of
# the program could share: the linker keeps one copy of each weak (inline,
# template) symbol, and if it kept the AVX-512 one a CPU without AVX-512
# would fault in it. Only the kernel's own namespace may appear, and the
# DW.ref.* data words that hold the address of the exception personality
# routine (emitted with -fPIC or the sanitizers: a pointer, no code).
#   cmake -DNM=nm -DOBJECTS=a.o -DNAMESPACE=avx2 -P kernel_symbols.cmake
execute_process(COMMAND ${NM} -C --defined-only ${OBJECTS} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${OBJECTS}")
endif()
string(REPLACE "\n" ";" lines "${out}")
set(bad "")
foreach(line IN LISTS lines)
  if(line MATCHES "^[0-9a-fA-F]* [WVu] (.*)$")
    set(sym "${CMAKE_MATCH_1}")
    if(NOT sym MATCHES "granlift::contact::${NAMESPACE}::" AND NOT sym MATCHES "^DW\\.ref\\.")
      string(APPEND bad "  ${sym}\n")
    endif()
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "kernel ${NAMESPACE} defines shared (weak) symbols:\n${bad}")
endif()
message(STATUS "kernel ${NAMESPACE}: no shared symbols")
