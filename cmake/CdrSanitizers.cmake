# Sanitizer and fuzzing builds (issue #6). Both are off by default, so the
# normal build (gcc, RelWithDebInfo) is unchanged.
#
#   -DCDR_SANITIZE=address,undefined   ASan + UBSan (+ LSan, part of ASan) on
#                                      every target; any report aborts
#   -DCDR_SANITIZE=thread              TSan; run only `ctest -L tsan-safe`
#                                      (Debian's gRPC/absl are not built for it)
#   -DCDR_FUZZ=ON                      (clang only) the libFuzzer harnesses in
#                                      fuzz/; every target is also compiled with
#                                      -fsanitize=fuzzer-no-link for coverage.
#                                      Combine with CDR_SANITIZE=address,undefined.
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
  add_compile_options(-fsanitize=fuzzer-no-link)
  message(STATUS "cdr: libFuzzer harnesses in fuzz/")
endif()

