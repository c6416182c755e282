# cdr-load: load generator for cdr-server over async gRPC (closed and open
# loop, several targets with client-side round-robin). docs/benchmarks.md's service
# throughput figures come from it. TLS channel credentials are cdr-cli's
# (clients/cli/remote.h). Off with -DCDR_BUILD_LOAD=OFF (and so its
# capacity tests, tests/load).
if(NOT CDR_BUILD_LOAD)
  return()
endif()
add_executable(cdr-load main.cc histogram.h workload.cc workload.h)
target_compile_definitions(cdr-load PRIVATE CDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cdr-load PRIVATE cdr::version cdr::api cdr::proto cdr::cli_remote cdr::flags gRPC::grpc++ CLI11::CLI11
  absl::status absl::statusor absl::strings absl::str_format absl::synchronization Threads::Threads)
