// An input file that cannot be used: names the file, the field and what is wrong. The
// base of every loader's error (ScenarioError, CalibrationError), so callers can report
// any of them the same way.
#pragma once

#include <stdexcept>
#include <string>

namespace mvpc {

class FileFieldError : public std::runtime_error {
 public:
  FileFieldError(const std::string& file, const std::string& field, const std::string& what)
      : std::runtime_error(file + ": " + field + ": " + what), file_(file), field_(field) {}
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_, field_;
};

}  // namespace mvpc
