# cdr::api — the wire schema (cdr::v1 protobuf) <-> core conversion with the
# documented defaults, the JSON mapping, and the request entry points shared
# by the CLI's embedded mode and the server. Core never sees protobuf.
cdr_cc_library(NAME api
  SRCS defaults.cc convert.cc engine.cc json.cc
  HDRS defaults.h convert.h engine.h json.h
  DEPS cdr::resolver cdr::proto absl::status absl::statusor absl::strings absl::time)
