#pragma once
/// A measured figure of a test, recorded as a property of the running test (so it appears in
/// the ctest/GoogleTest XML report) and printed, with enough digits to be quoted in the docs.
#include <cstdio>
#include <gtest/gtest.h>
#include <string>

namespace excavator::testing {

inline void record_measurement(const std::string& key, double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6e", value);
  ::testing::Test::RecordProperty(key, text);
  std::printf("[ MEASURED ] %s = %s\n", key.c_str(), text);
}

}  // namespace excavator::testing
