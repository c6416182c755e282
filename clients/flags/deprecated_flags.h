// Old flag spellings kept for one release: before a program parses its
// command line, every old spelling is rewritten to the dialect's flag
// (docs/operations.md#flag-dialect) and one line on stderr names the new flag.
// The old spellings appear in no --help.
#ifndef CDR_CLIENTS_FLAGS_DEPRECATED_FLAGS_H_
#define CDR_CLIENTS_FLAGS_DEPRECATED_FLAGS_H_

#include <functional>
#include <string>
#include <vector>

namespace cdr::flags {

struct Rename {
  std::string old_name;  // "--target"
  std::string new_name;  // "--server": named in the deprecation line
  // The arguments that replace `old_name VALUE` (or `old_name=VALUE`); null:
  // {new_name, VALUE}. May return nothing (the old value meant the default).
  std::function<std::vector<std::string>(const std::string& value)> convert = nullptr;
  // The old flag took a value where the new one of the same name is a switch
  // (`--json PATH`): rewritten only when a value follows (`--json=X`, or a
  // next argument that is "-" or does not start with "-").
  bool same_name_switch = false;
};

// Seconds as text from a count of milliseconds ("250" -> "0.25"); empty for
// anything that is not a number.
std::string MillisecondsToSeconds(const std::string& ms);

// {new_name, v1, new_name, v2, ...} for a comma-separated "v1,v2,...": an old
// list-valued flag rewritten as the dialect's repeated flag.
std::vector<std::string> RepeatFlag(const std::string& new_name, const std::string& list);

// `args` (argv[1..], no program name) with every old spelling of `renames`
// rewritten, and one line "PROGRAM: --old is deprecated, use --new" per old
// spelling used appended to `warnings`. Everything after "--" is left alone.
std::vector<std::string> RewriteDeprecated(const std::vector<std::string>& args,
                                           const std::vector<Rename>& renames,
                                           const std::string& program,
                                           std::vector<std::string>* warnings);

// Holds a rewritten command line for a parser that takes (argc, argv):
// prints the deprecation lines on stderr once, at construction.
class RewrittenArgv {
 public:
  RewrittenArgv(int argc, const char* const* argv, const std::vector<Rename>& renames,
                const std::string& program);
  int argc() const { return static_cast<int>(pointers_.size()) - 1; }
  char** argv() { return pointers_.data(); }

 private:
  std::vector<std::string> args_;
  std::vector<char*> pointers_;  // into args_, null-terminated
};

}  // namespace cdr::flags

#endif  // CDR_CLIENTS_FLAGS_DEPRECATED_FLAGS_H_
