// IdFilter: exactly the named identifiers pass; out-of-range identifiers are refused.
#include <gtest/gtest.h>

#include "hal/can/id_filter.hpp"

namespace hal::can {
namespace {

TEST(IdFilter, OnlyAcceptsExactlyTheNamedIdentifiers) {
  const auto filter = IdFilter::only({0x101, 0x102, 0x7FF, 0x101});
  ASSERT_TRUE(filter.has_value());
  EXPECT_EQ(filter->accepted_count(), 3U) << "duplicates count once";
  for (std::uint16_t id = 0; id <= kMaxStandardId; ++id) {
    const bool named = id == 0x101 || id == 0x102 || id == 0x7FF;
    EXPECT_EQ(filter->accepts(id), named) << "identifier 0x" << std::hex << id;
  }
}

TEST(IdFilter, RefusesAnIdentifierAboveElevenBitsAndNamesIt) {
  const auto filter = IdFilter::only({0x100, 0x800, 0x900});
  ASSERT_FALSE(filter.has_value());
  EXPECT_EQ(filter.error(), 0x800) << "the first offending identifier";
}

TEST(IdFilter, AllAcceptsEveryStandardIdentifierAndNoneAcceptsNothing) {
  const IdFilter all = IdFilter::all();
  EXPECT_TRUE(all.accepts_all());
  EXPECT_EQ(all.accepted_count(), 2048U);
  EXPECT_TRUE(all.accepts(0));
  EXPECT_TRUE(all.accepts(0x7FF));
  EXPECT_FALSE(all.accepts(0x800)) << "no standard frame has this identifier";
  const IdFilter none = IdFilter::none();
  EXPECT_EQ(none.accepted_count(), 0U);
  EXPECT_FALSE(none.accepts(0));
}

}  // namespace
}  // namespace hal::can
