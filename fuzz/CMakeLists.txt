# libFuzzer harnesses (docs/hardening.md#fuzzing), built only with -DCDR_FUZZ=ON and clang
# (cmake/CdrSanitizers.cmake); meant to be combined with
# -DCDR_SANITIZE=address,undefined. The seed corpora are generated at build
# time from the paper scenarios and bad_inputs/ (cdr-fuzz-seeds), into
# <build>/fuzz/corpus/{json,proto}. Long runs: scripts/ci-fuzz.sh.
cdr_cc_library(NAME fuzz_engine
  SRCS fuzz_engine.cc
  HDRS fuzz_engine.h
  DEPS cdr::api absl::status absl::time)

foreach(_fuzzer json_request_fuzzer proto_request_fuzzer)
  add_executable(${_fuzzer} ${_fuzzer}.cc)
  target_link_libraries(${_fuzzer} PRIVATE cdr::fuzz_engine)
  target_link_options(${_fuzzer} PRIVATE -fsanitize=fuzzer)
endforeach()
# Coverage only where the fuzzers look: the harnesses, cdr::fuzz_engine and
# the project libraries under it (api, proto, core); the test binaries of the
# same build dir stay uninstrumented (cmake/CdrSanitizers.cmake).
cdr_fuzz_instrument(json_request_fuzzer proto_request_fuzzer)

add_executable(cdr-fuzz-seeds make_seeds.cc)
target_link_libraries(cdr-fuzz-seeds PRIVATE cdr::api)

file(GLOB _scenarios CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/clients/scenarios/paper/*.json)
file(GLOB _bad_inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/*.json)
set(_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_custom_command(OUTPUT ${_corpus}/stamp
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_corpus}
  COMMAND cdr-fuzz-seeds ${_corpus} ${_scenarios} --as-is ${_bad_inputs}
  COMMAND ${CMAKE_COMMAND} -E touch ${_corpus}/stamp
  DEPENDS cdr-fuzz-seeds ${_scenarios} ${_bad_inputs}
  COMMENT "Fuzz seed corpora from the paper scenarios and fuzz/bad_inputs")
add_custom_target(fuzz_seed_corpus ALL DEPENDS ${_corpus}/stamp)

# Every seed once (no mutation): a regression test of the harnesses.
add_test(NAME Fuzz.JsonRequestSeedCorpus
  COMMAND json_request_fuzzer -runs=0 ${_corpus}/json)
add_test(NAME Fuzz.ProtoRequestSeedCorpus
  COMMAND proto_request_fuzzer -runs=0 ${_corpus}/proto)
set_tests_properties(Fuzz.JsonRequestSeedCorpus Fuzz.ProtoRequestSeedCorpus
  PROPERTIES LABELS fuzz TIMEOUT 120)
