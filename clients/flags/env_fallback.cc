#include "clients/flags/env_fallback.h"

#include <cctype>

namespace cdr::flags {

std::string EnvName(const std::string& long_flag) {
  std::string name = long_flag;
  while (!name.empty() && name.front() == '-') name.erase(name.begin());
  std::string env = "CDR_";
  for (char c : name) env += c == '-' ? '_' : static_cast<char>(std::toupper(c));
  return env;
}

CLI::Option* WithEnv(CLI::Option* option) {
  const std::vector<std::string>& names = option->get_lnames();
  if (!names.empty()) option->envname(EnvName(names.front()));
  return option;
}

}  // namespace cdr::flags
