// CRC-8 SAE J1850 against published check values and a bitwise reference.
//
// Expected values come from outside the implementation:
// - "123456789" -> 0x4B: the check value of CRC-8/SAE-J1850 in the Rocksoft/RevEng catalogue
//   (width 8, poly 0x1D, init 0xFF, refin/refout false, xorout 0xFF).
// - The seven data sets of AUTOSAR's "Specification of CRC Routines" (SWS_Crc, section
//   "8-bit SAE J1850 CRC Calculation") for Crc_CalculateCRC8. docs/PROTOCOL.md works one of
//   them (F2 01 83 -> 0x37) through by hand, bit by bit.
#include "hal/protocol/crc8_sae_j1850.hpp"

#include <array>
#include <cstdint>
#include <gtest/gtest.h>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "reference_codec.hpp"

namespace {

using hal::protocol::crc8_sae_j1850;
using hal::protocol::crc8_sae_j1850_continue;

std::span<const std::uint8_t> bytes_of(std::string_view text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

TEST(Crc8SaeJ1850, CheckValueOf123456789Is0x4B) {
  EXPECT_EQ(crc8_sae_j1850(bytes_of("123456789")), 0x4BU);
  EXPECT_EQ(hal::protocol::kCrc8SaeJ1850Check, 0x4BU);
}

struct AutosarExample {
  std::vector<std::uint8_t> data;
  std::uint8_t crc;
};

TEST(Crc8SaeJ1850, MatchesTheAutosarCrcLibraryExamples) {
  const std::vector<AutosarExample> examples{
      {{0x00, 0x00, 0x00, 0x00}, 0x59},
      {{0xF2, 0x01, 0x83}, 0x37},
      {{0x0F, 0xAA, 0x00, 0x55}, 0x79},
      {{0x00, 0xFF, 0x55, 0x11}, 0xB8},
      {{0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}, 0xCB},
      {{0x92, 0x6B, 0x55}, 0x8C},
      {{0xFF, 0xFF, 0xFF, 0xFF}, 0x74},
  };
  for (const AutosarExample& example : examples) {
    EXPECT_EQ(crc8_sae_j1850(example.data), example.crc)
        << "example with " << example.data.size() << " bytes, first 0x" << std::hex << int{example.data.front()};
  }
}

TEST(Crc8SaeJ1850, OfNoBytesIsInitXorOut) {
  // init 0xFF, nothing shifted, final XOR 0xFF.
  EXPECT_EQ(crc8_sae_j1850({}), 0x00U);
}

TEST(Crc8SaeJ1850, TableDrivenEqualsBitwiseReferenceOnRandomData) {
  std::mt19937 rng(20240611U);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::size_t> length(0, 64);
  for (int n = 0; n < 5000; ++n) {
    std::vector<std::uint8_t> data(length(rng));
    for (std::uint8_t& b : data) {
      b = static_cast<std::uint8_t>(byte(rng));
    }
    ASSERT_EQ(crc8_sae_j1850(data), hal_protocol_test::reference_crc8_sae_j1850(data))
        << "random data set " << n << " of " << data.size() << " bytes";
  }
}

TEST(Crc8SaeJ1850, ContinuingEqualsOneCallOverTheConcatenation) {
  // AUTOSAR's Crc_CalculateCRC8(..., start = previous result, IsFirstCall = false) semantics.
  const std::array<std::uint8_t, 9> digits{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  const std::span<const std::uint8_t> all(digits);
  for (std::size_t split = 0; split <= all.size(); ++split) {
    const std::uint8_t first = crc8_sae_j1850(all.first(split));
    EXPECT_EQ(crc8_sae_j1850_continue(first, all.subspan(split)), 0x4BU) << "split at " << split;
  }
  EXPECT_EQ(crc8_sae_j1850_continue(0x00U, all), 0x4BU) << "0x00 is the CRC of no bytes";
}

}  // namespace
