cdr_cc_library(NAME trellis
  SRCS trellis.cc path_count.cc prefix_search.cc path_enumerator.cc
  HDRS trellis.h path_count.h prefix_search.h path_enumerator.h
  DEPS cdr::common absl::status absl::statusor absl::strings)
