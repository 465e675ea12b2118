// Reading Ipopt's derivative checker output (IpoptRunner::checkDerivatives) in a test.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace mvpc::test {

inline int countOf(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1))
    ++n;
  return n;
}

// Both orders checked and nothing found. Ipopt 3.11 prints "Derivative checker detected N
// error(s)." when an entry is off, and marks each suspicious entry with a leading '*'.
inline void expectCleanDerivatives(const std::string& out) {
  ASSERT_FALSE(out.empty());
  EXPECT_NE(out.find("Starting derivative checker for first derivatives"), std::string::npos);
  EXPECT_NE(out.find("Starting derivative checker for second derivatives"), std::string::npos);
  EXPECT_NE(out.find("No errors detected by derivative checker"), std::string::npos)
      << "Ipopt's derivative checker output:\n"
      << out;
  EXPECT_EQ(out.find("Derivative checker detected"), std::string::npos);
  EXPECT_EQ(countOf(out, "\n* "), 0);
}

}  // namespace mvpc::test
