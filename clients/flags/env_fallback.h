// The dialect's environment fallback: flag `--some-name` falls back to the
// variable CDR_SOME_NAME (flag > environment > default), as in cdr-server.
#ifndef CDR_CLIENTS_FLAGS_ENV_FALLBACK_H_
#define CDR_CLIENTS_FLAGS_ENV_FALLBACK_H_

#include <string>

#include <CLI/CLI.hpp>

namespace cdr::flags {

// "CDR_SOME_NAME" for "--some-name" (the long name of `option`).
std::string EnvName(const std::string& long_flag);

// Sets `option`'s environment fallback to EnvName of its long name; returns it.
CLI::Option* WithEnv(CLI::Option* option);

}  // namespace cdr::flags

#endif  // CDR_CLIENTS_FLAGS_ENV_FALLBACK_H_
