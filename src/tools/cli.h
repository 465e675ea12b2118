// Small command-line helpers shared by the tools.
#pragma once

#include <cstdlib>
#include <string>

namespace mvpc::tools {

// Whole-string base-10 integer; false on anything else (empty, trailing text).
inline bool parseLong(const std::string& text, long* value) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') return false;
  *value = v;
  return true;
}

}  // namespace mvpc::tools
