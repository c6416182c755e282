# The flag dialect shared by the command-line programs: old spellings rewritten
# to the dialect's names (with a deprecation line), environment fallbacks.
cdr_cc_library(NAME flags
  SRCS deprecated_flags.cc env_fallback.cc
  HDRS deprecated_flags.h env_fallback.h
  DEPS CLI11::CLI11 absl::strings)
