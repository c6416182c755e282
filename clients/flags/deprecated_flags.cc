#include "clients/flags/deprecated_flags.h"

#include <cstdio>
#include <sstream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"

namespace cdr::flags {

std::string MillisecondsToSeconds(const std::string& ms) {
  double v = 0;
  if (!absl::SimpleAtod(ms, &v)) return "";
  std::ostringstream s;
  s.precision(15);
  s << v / 1000.0;
  return s.str();
}

std::vector<std::string> RepeatFlag(const std::string& new_name, const std::string& list) {
  std::vector<std::string> out;
  for (absl::string_view part : absl::StrSplit(list, ',', absl::SkipWhitespace())) {
    out.push_back(new_name);
    out.emplace_back(part);
  }
  return out;
}

std::vector<std::string> RewriteDeprecated(const std::vector<std::string>& args,
                                           const std::vector<Rename>& renames,
                                           const std::string& program,
                                           std::vector<std::string>* warnings) {
  std::vector<std::string> out;
  std::vector<const Rename*> warned;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--") {
      out.insert(out.end(), args.begin() + i, args.end());
      break;
    }
    const Rename* rename = nullptr;
    std::string value;
    bool has_value = false, consumed_next = false;
    for (const Rename& r : renames) {
      if (arg == r.old_name) {
        const bool next_is_value =
            i + 1 < args.size() && (args[i + 1] == "-" || args[i + 1].rfind('-', 0) != 0);
        if (r.same_name_switch && !next_is_value) continue;
        rename = &r;
        if (i + 1 < args.size()) {
          value = args[i + 1];
          has_value = consumed_next = true;
        }
      } else if (arg.rfind(r.old_name + "=", 0) == 0) {
        rename = &r;
        value = arg.substr(r.old_name.size() + 1);
        has_value = true;
      }
      if (rename != nullptr) break;
    }
    if (rename == nullptr || !has_value) {
      out.push_back(arg);  // not an old spelling, or one missing its value: the parser says so
      continue;
    }
    std::vector<std::string> replacement = rename->convert
                                               ? rename->convert(value)
                                               : std::vector<std::string>{rename->new_name, value};
    if (consumed_next) ++i;
    out.insert(out.end(), replacement.begin(), replacement.end());
    bool seen = false;
    for (const Rename* w : warned) seen = seen || w == rename;
    if (!seen) {
      warned.push_back(rename);
      warnings->push_back(program + ": " + rename->old_name + " is deprecated, use " +
                          rename->new_name + " (the old spelling goes in the next release)");
    }
  }
  return out;
}

RewrittenArgv::RewrittenArgv(int argc, const char* const* argv, const std::vector<Rename>& renames,
                             const std::string& program) {
  std::vector<std::string> in(argv + 1, argv + argc);
  std::vector<std::string> warnings;
  args_ = RewriteDeprecated(in, renames, program, &warnings);
  args_.insert(args_.begin(), argc > 0 ? argv[0] : program);
  for (const std::string& w : warnings) std::fprintf(stderr, "%s\n", w.c_str());
  for (std::string& a : args_) pointers_.push_back(a.data());
  pointers_.push_back(nullptr);
}

}  // namespace cdr::flags
