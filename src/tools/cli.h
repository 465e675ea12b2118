// Small command-line helpers shared by the tools.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace mvpc::tools {

// Whole-string base-10 integer; false on anything else (empty, trailing text, beyond long).
inline bool parseLong(const std::string& text, long* value) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE) return false;
  *value = v;
  return true;
}

// Whole-string finite number; false on anything else.
inline bool parseDouble(const std::string& text, double* value) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

// Options `--name VALUE` (names in `valued`) and `--flag` (in `flags`), `--help`/`-h`,
// and positional arguments, in any order.
struct CommandLine {
  std::map<std::string, std::string> values;
  std::set<std::string> flags;
  std::vector<std::string> positional;
  bool help = false;

  bool has(const std::string& name) const { return values.count(name) > 0; }
  bool flag(const std::string& name) const { return flags.count(name) > 0; }
  std::string value(const std::string& name, const std::string& fallback = "") const {
    const auto it = values.find(name);
    return it == values.end() ? fallback : it->second;
  }
};

// False, with *error naming the argument, for an unknown option or a missing value.
inline bool parseCommandLine(int argc, char** argv, const std::set<std::string>& valued,
                             const std::set<std::string>& flags, CommandLine* out,
                             std::string* error) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      out->help = true;
    } else if (flags.count(arg)) {
      out->flags.insert(arg);
    } else if (valued.count(arg)) {
      if (i + 1 >= argc) {
        *error = arg + " needs a value";
        return false;
      }
      out->values[arg] = argv[++i];
    } else if (arg.rfind("--", 0) == 0) {
      *error = "unknown option " + arg;
      return false;
    } else {
      out->positional.push_back(arg);
    }
  }
  return true;
}

// The usual handling of parseCommandLine's result: an error is printed with the usage
// (status 2), --help prints the usage (status 0). Returns the status to exit with now, or
// -1 to go on.
inline int commandLineExit(bool parsed, const CommandLine& args, const std::string& error,
                           void (*usage)(std::ostream&)) {
  if (!parsed) {
    std::cerr << "error: " << error << "\n";
    usage(std::cerr);
    return 2;
  }
  if (args.help) {
    usage(std::cout);
    return 0;
  }
  return -1;
}

}  // namespace mvpc::tools
