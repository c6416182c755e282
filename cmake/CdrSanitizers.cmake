# Sanitizer and fuzzing builds (docs/hardening.md). Both are off by default, so the
# normal build (gcc, RelWithDebInfo) is unchanged.
#
#   -DCDR_SANITIZE=address,undefined   ASan + UBSan (+ LSan, part of ASan) on
#                                      every target; any report aborts
#   -DCDR_SANITIZE=thread              TSan; run only `ctest -L tsan-safe`
#                                      (Debian's gRPC/absl are not built for it)
#   -DCDR_FUZZ=ON                      (clang only) the libFuzzer harnesses in
#                                      fuzz/; the harnesses and the project
#                                      libraries they link (cdr_fuzz_instrument)
#                                      get -fsanitize=fuzzer-no-link coverage,
#                                      nothing else (tests, server, clients
#                                      build as without it). Combine with
#                                      CDR_SANITIZE=address,undefined.
set(CDR_SANITIZE "" CACHE STRING
  "Sanitizers for every target: empty, address,undefined, or thread")
option(CDR_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)

if(CDR_SANITIZE)
  if(CDR_SANITIZE MATCHES "thread" AND CDR_SANITIZE MATCHES "address")
    message(FATAL_ERROR "CDR_SANITIZE: thread cannot be combined with address")
  endif()
  # Reports abort (non-zero exit, so the test fails) instead of continuing;
  # frame pointers give whole stacks at -O1.
  add_compile_options(-fsanitize=${CDR_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CDR_SANITIZE})
  message(STATUS "cdr: sanitizers ${CDR_SANITIZE}")
endif()

if(CDR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CDR_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  message(STATUS "cdr: libFuzzer harnesses in fuzz/")
endif()

# cdr_fuzz_instrument(<target>...): compiles each target and every library of
# this project in its link closure (through aliases, INTERFACE and LINK_ONLY
# links; imported targets skipped) with libFuzzer's coverage
# instrumentation, -fsanitize=fuzzer-no-link. Call it after the libraries are
# defined (fuzz/ is added after them). Other binaries that link an
# instrumented library need no fuzzer runtime: the sanitizer runtime defines
# the coverage callbacks.
function(cdr_fuzz_instrument)
  set(_todo ${ARGN})
  set(_seen "")
  while(_todo)
    list(POP_FRONT _todo _item)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" _item "${_item}")
    if(NOT TARGET "${_item}")
      continue()
    endif()
    get_target_property(_real "${_item}" ALIASED_TARGET)
    if(_real)
      set(_item "${_real}")
    endif()
    get_target_property(_imported "${_item}" IMPORTED)
    if(_imported OR "${_item}" IN_LIST _seen)
      continue()
    endif()
    list(APPEND _seen "${_item}")
    get_target_property(_type "${_item}" TYPE)
    set(_deps "")
    if(_type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(_deps "${_item}" INTERFACE_LINK_LIBRARIES)
    else()
      target_compile_options("${_item}" PRIVATE -fsanitize=fuzzer-no-link)
      get_target_property(_deps "${_item}" LINK_LIBRARIES)
    endif()
    if(_deps)
      list(APPEND _todo ${_deps})
    endif()
  endwhile()
  list(JOIN _seen " " _names)
  message(STATUS "cdr: libFuzzer coverage on ${_names}")
endfunction()

