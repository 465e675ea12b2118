// The bad-file check shared by the loaders' tests: a file of test/data/bad/ must be refused
// with a CalibrationError naming that file and the field, saying what is wrong.
#pragma once

#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include "mvpc_testbed/localisation/calibration.h"

namespace mvpc::test {

struct BadFile {
  const char* file;    // in test/data/bad/
  const char* field;   // what the error must name
  const char* phrase;  // and say
};

inline std::ostream& operator<<(std::ostream& out, const BadFile& bad) { return out << bad.file; }

template <class Load>
void expectRefused(const BadFile& bad, Load load) {
  const std::string path = std::string(MVPC_SOURCE_DIR) + "/test/data/bad/" + bad.file;
  try {
    load(path);
    ADD_FAILURE() << bad.file << " was accepted";
  } catch (const localisation::CalibrationError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), bad.field) << e.what();
    EXPECT_NE(std::string(e.what()).find(path + ": " + bad.field + ": "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(bad.phrase), std::string::npos) << e.what();
  }
}

}  // namespace mvpc::test
