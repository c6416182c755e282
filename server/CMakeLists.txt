# cdr-server: gRPC + REST + Prometheus metrics over a bounded worker pool.
# One small library per job; the pool knows no gRPC (unit-tested alone).
cdr_cc_library(NAME server_pool
  SRCS worker_pool.cc
  HDRS worker_pool.h memory_budget.h
  DEPS absl::status absl::time Threads::Threads)

cdr_cc_library(NAME server_options
  SRCS options.cc
  HDRS options.h
  DEPS cdr::server_pool cdr::resolver cdr::random absl::statusor absl::strings absl::time)

cdr_cc_library(NAME server_metrics
  SRCS metrics.cc
  HDRS metrics.h
  DEPS cdr::server_http prometheus-cpp::core absl::statusor absl::time)

cdr_cc_library(NAME server_dispatcher
  SRCS dispatcher.cc
  HDRS dispatcher.h
  DEPS cdr::api cdr::server_pool cdr::server_options cdr::server_metrics absl::str_format)

cdr_cc_library(NAME server_grpc
  SRCS grpc_service.cc
  HDRS grpc_service.h
  DEPS cdr::server_dispatcher cdr::server_metrics cdr::proto gRPC::grpc++)

find_package(OpenSSL REQUIRED)
cdr_cc_library(NAME server_tls
  SRCS tls.cc
  HDRS tls.h
  DEPS cdr::server_options gRPC::grpc++ OpenSSL::SSL OpenSSL::Crypto absl::statusor)

# HTTP/1.1 with hard limits on Boost.Beast (header-only) + OpenSSL; no gRPC.
cdr_cc_library(NAME server_http
  SRCS http_server.cc
  HDRS http_server.h
  DEPS cdr::server_options Boost::headers OpenSSL::SSL OpenSSL::Crypto Threads::Threads
       absl::statusor absl::strings absl::time)

cdr_cc_library(NAME server_rest
  SRCS rest_gateway.cc
  HDRS rest_gateway.h
  DEPS cdr::server_http cdr::server_dispatcher cdr::server_tls cdr::api absl::strings)

add_executable(cdr-server main.cc)
target_link_libraries(cdr-server PRIVATE cdr::version
  cdr::server_grpc cdr::server_rest cdr::server_tls cdr::server_metrics cdr::server_dispatcher
  gRPC::grpc++_reflection absl::synchronization
  # Whole archive: reflection must see every descriptor of the schema.
  # ($<LINK_LIBRARY:WHOLE_ARCHIVE,...> clashes with the plain cdr_proto the
  # libraries above bring, so the flags are spelled out.)
  -Wl,--whole-archive $<TARGET_FILE:cdr_proto> -Wl,--no-whole-archive)
add_dependencies(cdr-server cdr_proto)
