# cdr::api — the wire schema (cdr::v1 protobuf) <-> core conversion with the
# documented defaults, the JSON mapping, and the request entry points shared
# by the CLI's embedded mode and the server. Core never sees protobuf.
# GeographicLib (PkgConfig::GEOGRAPHICLIB, found in the top-level
# CMakeLists.txt) converts the geodetic form of an encounter to the ENU frame
# (geodetic.h): a wire-form concern, so core/ stays free of it.
cdr_cc_library(NAME api
  SRCS defaults.cc convert.cc engine.cc geodetic.cc json.cc maneuver_words.cc sector.cc
  HDRS defaults.h convert.h engine.h geodetic.h json.h maneuver_words.h sector.h
  DEPS cdr::resolver cdr::sector cdr::proto absl::status absl::statusor absl::strings absl::time
       PkgConfig::GEOGRAPHICLIB)
