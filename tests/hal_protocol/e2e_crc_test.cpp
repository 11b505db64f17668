// The E2E CRC of a frame: CRC-8 SAE J1850 over the data ID (low byte, high byte) and the
// payload bytes 1..DLC-1, in the AUTOSAR E2E profile 1 call sequence (e2e_frame.hpp).
#include <array>
#include <cstdint>
#include <gtest/gtest.h>
#include <random>
#include <span>
#include <vector>

#include "hal/protocol/e2e_frame.hpp"
#include "hal/protocol/excavator_messages.hpp"
#include "reference_codec.hpp"

namespace {

using hal::protocol::e2e_crc;

TEST(E2eCrc, MatchesAnIndependentAutosarProfile1Implementation) {
  // Vectors of the autosar-e2e Python package (MIT, a C implementation of AUTOSAR E2E
  // profile 1, data-ID mode BOTH, CRC at offset 0), test "e2e_p01_protect_both":
  // data ID 0x123, 8 bytes, counter 0 -> CRC 0xCC; counter 1 -> CRC 0x91.
  std::array<std::uint8_t, 8> frame{};
  EXPECT_EQ(e2e_crc(0x0123U, frame), 0xCCU);
  frame[1] = 0x01U;
  EXPECT_EQ(e2e_crc(0x0123U, frame), 0x91U);
}

TEST(E2eCrc, IsTheBitwiseCrcOverDataIdAndPayloadWithoutTheCrcByte) {
  std::mt19937 rng(7U);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> data_id(0, 0xFFFF);
  for (int n = 0; n < 5000; ++n) {
    std::vector<std::uint8_t> payload(static_cast<std::size_t>(2 + n % 7));
    for (std::uint8_t& b : payload) {
      b = static_cast<std::uint8_t>(byte(rng));
    }
    const auto id = static_cast<std::uint16_t>(data_id(rng));
    const std::uint8_t crc = e2e_crc(id, payload);
    ASSERT_EQ(crc, hal_protocol_test::reference_e2e_crc(id, payload)) << "data set " << n;
    payload[0] = static_cast<std::uint8_t>(payload[0] ^ 0xA5U);  // the CRC byte's old content
    ASSERT_EQ(e2e_crc(id, payload), crc) << "the CRC must not cover its own byte";
  }
}

TEST(E2eCrc, OfAFrameWithoutDataIsTheCrcOfTheDataIdAlone) {
  // Register 0x00 through 0x34 then 0x12 (data ID 0x1234, low byte first), polynomial 0x1D,
  // no final XOR: 0x1B, worked out by hand the way docs/PROTOCOL.md shows for F2 01 83.
  EXPECT_EQ(e2e_crc(0x1234U, {}), 0x1BU);
  const std::array<std::uint8_t, 1> only_crc_byte{0x5AU};
  EXPECT_EQ(e2e_crc(0x1234U, only_crc_byte), 0x1BU) << "a 1-byte payload is only the CRC byte";
}

TEST(E2eCrc, EverySingleAndDoubleBitErrorOfAProtectedFrameIsDetected) {
  // CRC-8 0x1D has Hamming distance 3 up to 8-byte frames: every 1- and 2-bit corruption of
  // the DLC bytes (CRC byte included) must fail the check, whatever the data.
  std::mt19937 rng(11U);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t dlc = 2; dlc <= 8; ++dlc) {
    for (int n = 0; n < 20; ++n) {
      std::vector<std::uint8_t> frame(dlc);
      for (std::uint8_t& b : frame) {
        b = static_cast<std::uint8_t>(byte(rng));
      }
      const std::uint16_t id = hal::protocol::EncoderBoomArm::kE2eDataId;
      frame[0] = e2e_crc(id, frame);
      const std::size_t bits = 8U * dlc;
      for (std::size_t a = 0; a < bits; ++a) {
        for (std::size_t b = a; b < bits; ++b) {
          std::vector<std::uint8_t> corrupted = frame;
          corrupted[a / 8U] = static_cast<std::uint8_t>(corrupted[a / 8U] ^ (1U << (a % 8U)));
          if (b != a) {
            corrupted[b / 8U] = static_cast<std::uint8_t>(corrupted[b / 8U] ^ (1U << (b % 8U)));
          }
          ASSERT_NE(corrupted[0], e2e_crc(id, corrupted))
              << "DLC " << dlc << ": flipping bits " << a << " and " << b << " went unnoticed";
        }
      }
    }
  }
}

TEST(E2eCrc, IsLinearSoDataIdsSeparateMessagesForAnyPayload) {
  // With register 0 and no final XOR the CRC is linear: crc(a ^ b) = crc(a) ^ crc(b). So
  // crc(id1, p) ^ crc(id2, p) = crc(id1 ^ id2, zeros) for EVERY payload p, and a frame of one
  // message can never pass the CRC check of another message of the same DLC if that value is
  // not 0. Checked here for linearity on random data, then for every pair of messages.
  std::mt19937 rng(3U);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int n = 0; n < 1000; ++n) {
    std::array<std::uint8_t, 8> a{};
    std::array<std::uint8_t, 8> b{};
    std::array<std::uint8_t, 8> x{};
    for (std::size_t i = 0; i < 8; ++i) {
      a[i] = static_cast<std::uint8_t>(byte(rng));
      b[i] = static_cast<std::uint8_t>(byte(rng));
      x[i] = static_cast<std::uint8_t>(a[i] ^ b[i]);
    }
    const auto id_a = static_cast<std::uint16_t>(byte(rng) << 8 | byte(rng));
    const auto id_b = static_cast<std::uint16_t>(byte(rng) << 8 | byte(rng));
    ASSERT_EQ(e2e_crc(id_a, a) ^ e2e_crc(id_b, b), e2e_crc(static_cast<std::uint16_t>(id_a ^ id_b), x));
  }

  struct Entry {
    std::uint32_t id;
    std::uint16_t data_id;
    std::size_t dlc;
  };
  std::vector<Entry> entries;
  std::apply(
      [&entries](auto... message) {
        (entries.push_back({decltype(message)::kId, decltype(message)::kE2eDataId, decltype(message)::kDlc}), ...);
      },
      hal::protocol::MessageTypes{});
  const std::array<std::uint8_t, 8> zeros{};
  int pairs = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    for (std::size_t j = i + 1; j < entries.size(); ++j) {
      if (entries[i].dlc != entries[j].dlc) {
        continue;  // a different length is rejected before the CRC
      }
      ++pairs;
      const auto difference = static_cast<std::uint16_t>(entries[i].data_id ^ entries[j].data_id);
      EXPECT_NE(e2e_crc(difference, std::span<const std::uint8_t>(zeros).first(entries[i].dlc)), 0U)
          << "messages 0x" << std::hex << entries[i].id << " and 0x" << entries[j].id
          << " could pass each other's CRC check";
    }
  }
  EXPECT_GT(pairs, 0) << "the protocol has messages of equal DLC; the check above must run";

  // A peer built from another protocol major version (top nibble of the data ID) fails too.
  for (unsigned major = 2; major < 16; ++major) {
    const auto difference = static_cast<std::uint16_t>((major ^ hal::protocol::kProtocolMajorVersion) << 12U);
    EXPECT_NE(e2e_crc(difference, zeros), 0U) << "major version " << major;
  }
}

TEST(E2eCounter, IsTheLowNibbleOfByte1AndWrapsAfter15) {
  const std::array<std::uint8_t, 3> payload{0xFFU, 0xA7U, 0x00U};
  EXPECT_EQ(hal::protocol::e2e_counter(payload), 0x7U);
  EXPECT_EQ(hal::protocol::e2e_counter(std::span<const std::uint8_t>(payload).first(1)), 0U);
  EXPECT_EQ(hal::protocol::e2e_next_counter(14U), 15U);
  EXPECT_EQ(hal::protocol::e2e_next_counter(15U), 0U);
}

}  // namespace
