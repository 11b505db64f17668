// The generated codec packs and unpacks every signal of every message exactly as the DBC says.
//
// The DBC is read at test time by the test's own reader (dbc_reader.hpp, no code shared with the
// generator) and every frame is compared with a bit-by-bit reference packer (reference_codec.hpp)
// that walks the DBC bit numbering where the generated code shifts 64-bit words. The same typed
// tests run over hal/excavator.dbc and over tests/hal_protocol/codec_features.dbc, which holds
// the features the project's DBC does not use (Motorola byte order, 1- and 52-bit fields,
// [0|0] limits, a message without payload), so the generator is proven for both.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "codec_features_messages.hpp"
#include "dbc_reader.hpp"
#include "hal/protocol/e2e_receiver.hpp"
#include "hal/protocol/excavator_messages.hpp"
#include "reference_codec.hpp"

namespace {

using hal::protocol::CodecStatus;
using hal::protocol::unpack;
using hal_protocol_test::bit_positions;
using hal_protocol_test::DbcFile;
using hal_protocol_test::DbcMessage;
using hal_protocol_test::DbcSignal;
using hal_protocol_test::Frame;
using hal_protocol_test::get_raw;
using hal_protocol_test::put_raw;
using hal_protocol_test::read_dbc;
using hal_protocol_test::reference_e2e_crc;
using hal_protocol_test::reference_frame;

struct ExcavatorDbc {
  static constexpr const char* kPath = EXCAVATOR_DBC_PATH;
};
struct FeaturesDbc {
  static constexpr const char* kPath = CODEC_FEATURES_DBC_PATH;
};

template <typename Source, typename MessageType>
struct Case {
  using Dbc = Source;
  using Message = MessageType;
};

template <typename Dbc, typename Tuple>
struct CasesOf;
template <typename Dbc, typename... Messages>
struct CasesOf<Dbc, std::tuple<Messages...>> {
  using type = ::testing::Types<Case<Dbc, Messages>...>;
};

const DbcFile& dbc_file(const std::string& path) {
  static std::map<std::string, DbcFile> cache;
  auto found = cache.find(path);
  if (found == cache.end()) {
    found = cache.emplace(path, read_dbc(path)).first;
  }
  return found->second;
}

/// physical = raw * scale + offset, written as the DBC defines it (with -ffp-contract=off
/// this is the exact double the generated decoder must produce).
double physical_of(const DbcSignal& signal, std::int64_t raw) {
  return static_cast<double>(raw) * signal.scale + signal.offset;
}

std::string bytes_text(const Frame& frame, std::size_t dlc) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string text;
  for (std::size_t i = 0; i < dlc; ++i) {
    text += kHex[frame[i] >> 4U];
    text += kHex[frame[i] & 0x0FU];
    text += ' ';
  }
  return text;
}

Frame as_frame(const std::array<std::uint8_t, 8>& data) {
  Frame frame{};
  std::copy(data.begin(), data.end(), frame.begin());
  return frame;
}

template <typename C>
class CodecConformance : public ::testing::Test {
 protected:
  using MessageType = typename C::Message;

  void SetUp() override {
    dbc_ = &dbc_file(C::Dbc::kPath);
    message_ = dbc_->message(std::string(MessageType::kName));
    ASSERT_NE(message_, nullptr) << MessageType::kName << " is generated but not in " << C::Dbc::kPath;
    payload_ = message_->payload();
    ASSERT_EQ(payload_.size(), MessageType::kSignalCount) << MessageType::kName;
  }

  /// A raw value the DBC accepts: a listed VAL_ entry for enums, else uniform in the limits.
  std::int64_t random_valid_raw(const DbcSignal& signal) {
    if (!signal.values.empty()) {
      std::uniform_int_distribution<std::size_t> pick(0, signal.values.size() - 1U);
      return std::next(signal.values.begin(), static_cast<std::ptrdiff_t>(pick(rng_)))->first;
    }
    return std::uniform_int_distribution<std::int64_t>(signal.raw_min, signal.raw_max)(rng_);
  }

  std::vector<std::int64_t> random_valid_raws() {
    std::vector<std::int64_t> raws;
    for (const DbcSignal* signal : payload_) {
      raws.push_back(random_valid_raw(*signal));
    }
    return raws;
  }

  /// The message with every payload signal set to the physical value of `raws`.
  MessageType message_from(const std::vector<std::int64_t>& raws) {
    MessageType msg{};
    for (std::size_t i = 0; i < payload_.size(); ++i) {
      EXPECT_TRUE(set_signal(msg, i, physical_of(*payload_[i], raws[i])))
          << MessageType::kName << "." << payload_[i]->name << " raw " << raws[i];
    }
    return msg;
  }

  bool is_valid_raw(const DbcSignal& signal, std::int64_t raw) const {
    if (raw < signal.raw_min || raw > signal.raw_max) {
      return false;
    }
    return signal.values.empty() || signal.values.count(raw) != 0U;
  }

  /// Frame bits no signal of the message occupies (must always be sent as 0).
  std::vector<unsigned> unused_bits() const {
    std::set<unsigned> used;
    for (const DbcSignal& signal : message_->signals) {
      for (const unsigned bit : bit_positions(signal)) {
        used.insert(bit);
      }
    }
    std::vector<unsigned> unused;
    for (unsigned bit = 0; bit < 64U; ++bit) {
      if (used.count(bit) == 0U) {
        unused.push_back(bit);
      }
    }
    return unused;
  }

  const DbcFile* dbc_ = nullptr;
  const DbcMessage* message_ = nullptr;
  std::vector<const DbcSignal*> payload_;
  std::mt19937_64 rng_{0x5EEDU};
};

TYPED_TEST_SUITE_P(CodecConformance);

TYPED_TEST_P(CodecConformance, ConstantsAreTheDbcs) {
  using Message = typename TestFixture::MessageType;
  const DbcMessage& dbc = *this->message_;
  EXPECT_EQ(Message::kId, dbc.id);
  EXPECT_EQ(Message::kDlc, dbc.dlc);
  EXPECT_EQ(static_cast<long>(Message::kCycleTime_ms), dbc.cycle_time_ms);
  EXPECT_EQ(static_cast<long>(Message::kE2eDataId), dbc.e2e_data_id);
  EXPECT_EQ(std::string(Message::kSender), dbc.sender);
  const auto lockstep = dbc.attributes.find("HilLockstepOnly");
  EXPECT_EQ(Message::kLockstepOnly, lockstep != dbc.attributes.end() && lockstep->second == 1);
  // kSignals of a message without payload is a zero-length array: never index it.
  if constexpr (Message::kSignalCount > 0U) {
    for (std::size_t i = 0; i < this->payload_.size(); ++i) {
      const DbcSignal& expected = *this->payload_[i];
      const hal::protocol::SignalInfo& info = Message::kSignals[i];
      SCOPED_TRACE(std::string(Message::kName) + "." + expected.name);
      EXPECT_EQ(std::string(info.name), expected.name);
      EXPECT_EQ(std::string(info.unit), expected.unit);
      EXPECT_EQ(info.start_bit, expected.start);
      EXPECT_EQ(info.length, expected.length);
      EXPECT_EQ(info.little_endian, expected.little_endian);
      EXPECT_EQ(info.is_signed, expected.is_signed);
      EXPECT_EQ(info.scale, expected.scale);
      EXPECT_EQ(info.offset, expected.offset);
      if (expected.minimum == 0.0 && expected.maximum == 0.0) {
        // [0|0] means "the whole field"; the generator states the limits it derived.
        EXPECT_DOUBLE_EQ(info.minimum, physical_of(expected, expected.raw_min));
        EXPECT_DOUBLE_EQ(info.maximum, physical_of(expected, expected.raw_max));
      } else {
        EXPECT_EQ(info.minimum, expected.minimum);
        EXPECT_EQ(info.maximum, expected.maximum);
      }
    }
  }
  // The E2E header sits where e2e_frame.hpp assumes: CRC = byte 0, counter = low nibble of byte 1.
  const DbcSignal* crc = dbc.signal("E2eCrc");
  const DbcSignal* counter = dbc.signal("E2eCounter");
  ASSERT_NE(crc, nullptr);
  ASSERT_NE(counter, nullptr);
  EXPECT_EQ(bit_positions(*crc), (std::vector<unsigned>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(bit_positions(*counter), (std::vector<unsigned>{8, 9, 10, 11}));
  EXPECT_EQ(hal::protocol::kE2eCrcByte, 0U);
  EXPECT_EQ(hal::protocol::kE2eCounterByte, 1U);
}

TYPED_TEST_P(CodecConformance, PackedFramesEqualTheBitByBitReference) {
  using Message = typename TestFixture::MessageType;
  constexpr int kFrames = 2000;
  for (int n = 0; n < kFrames; ++n) {
    const std::vector<std::int64_t> raws = this->random_valid_raws();
    // Counters beyond 15 check that only the low nibble is sent.
    const auto counter = static_cast<std::uint8_t>(n % 256);
    const hal::protocol::PackedFrame packed = pack(this->message_from(raws), counter);
    const Frame expected = reference_frame(*this->message_, raws, counter);
    ASSERT_TRUE(packed.result.ok()) << Message::kName << " frame " << n;
    ASSERT_EQ(packed.id, Message::kId);
    ASSERT_EQ(packed.dlc, Message::kDlc);
    ASSERT_EQ(as_frame(packed.data), expected)
        << Message::kName << " frame " << n << ": packed " << bytes_text(as_frame(packed.data), 8) << "expected "
        << bytes_text(expected, 8);

    const auto decoded = unpack<Message>(packed.payload());
    ASSERT_TRUE(decoded.ok()) << Message::kName << " frame " << n;
    for (std::size_t i = 0; i < this->payload_.size(); ++i) {
      ASSERT_EQ(get_signal(decoded.msg, i), physical_of(*this->payload_[i], raws[i]))
          << Message::kName << "." << this->payload_[i]->name << " raw " << raws[i];
    }
  }
}

TYPED_TEST_P(CodecConformance, EveryGridValueSurvivesPackAndUnpack) {
  using Message = typename TestFixture::MessageType;
  // Every raw value of fields up to 2^20 values (all the project's signals), else the
  // extremes, the neighbourhood of zero and 100 000 random ones.
  constexpr std::int64_t kExhaustiveUpTo = std::int64_t{1} << 20;
  for (std::size_t i = 0; i < this->payload_.size(); ++i) {
    const DbcSignal& signal = *this->payload_[i];
    std::vector<std::int64_t> candidates;
    if (!signal.values.empty()) {
      for (const auto& [raw, name] : signal.values) {
        candidates.push_back(raw);
      }
    } else if (signal.raw_max - signal.raw_min < kExhaustiveUpTo) {
      for (std::int64_t raw = signal.raw_min; raw <= signal.raw_max; ++raw) {
        candidates.push_back(raw);
      }
    } else {
      for (const std::int64_t raw : {signal.raw_min, signal.raw_min + 1, std::int64_t{-1}, std::int64_t{0},
                                     std::int64_t{1}, signal.raw_max - 1, signal.raw_max}) {
        if (raw >= signal.raw_min && raw <= signal.raw_max) {
          candidates.push_back(raw);
        }
      }
      for (int n = 0; n < 100000; ++n) {
        candidates.push_back(this->random_valid_raw(signal));
      }
    }
    std::vector<std::int64_t> raws = this->random_valid_raws();
    std::size_t failures = 0;
    for (const std::int64_t raw : candidates) {
      raws[i] = raw;
      const hal::protocol::PackedFrame packed = pack(this->message_from(raws), 0);
      const std::int64_t sent = get_raw(as_frame(packed.data), signal);
      const auto decoded = unpack<Message>(packed.payload());
      const bool good =
          packed.result.ok() && sent == raw && decoded.ok() && get_signal(decoded.msg, i) == physical_of(signal, raw);
      if (!good && ++failures <= 5U) {
        ADD_FAILURE() << Message::kName << "." << signal.name << ": raw " << raw << " (physical "
                      << physical_of(signal, raw) << ") was sent as raw " << sent << " and decoded as "
                      << get_signal(decoded.msg, i);
      }
    }
    EXPECT_EQ(failures, 0U) << Message::kName << "." << signal.name << " of " << candidates.size() << " values";
  }
}

TYPED_TEST_P(CodecConformance, PackRoundsToTheNearestGridValue) {
  using Message = typename TestFixture::MessageType;
  for (std::size_t i = 0; i < this->payload_.size(); ++i) {
    const DbcSignal& signal = *this->payload_[i];
    if (signal.scale == 1.0 && signal.offset == 0.0) {
      continue;  // integer and enum signals take integers only (set_signal refuses fractions)
    }
    for (int n = 0; n < 2000; ++n) {
      std::vector<std::int64_t> raws = this->random_valid_raws();
      const std::int64_t raw = std::clamp(raws[i], signal.raw_min + 1, signal.raw_max - 1);
      for (const auto& [fraction, expected_raw] :
           std::vector<std::pair<double, std::int64_t>>{{0.4, raw}, {-0.4, raw}, {0.6, raw + 1}, {-0.6, raw - 1}}) {
        raws[i] = raw;
        Message msg = this->message_from(raws);
        ASSERT_TRUE(set_signal(msg, i, physical_of(signal, raw) + fraction * signal.scale));
        const hal::protocol::PackedFrame packed = pack(msg, 0);
        ASSERT_TRUE(packed.result.ok());
        ASSERT_EQ(get_raw(as_frame(packed.data), signal), expected_raw)
            << Message::kName << "." << signal.name << ": raw " << raw << " + " << fraction;
      }
    }
  }
}

TYPED_TEST_P(CodecConformance, PackClampsOutOfRangeValuesAndSaysSo) {
  using Message = typename TestFixture::MessageType;
  for (std::size_t i = 0; i < this->payload_.size(); ++i) {
    const DbcSignal& signal = *this->payload_[i];
    SCOPED_TRACE(std::string(Message::kName) + "." + signal.name);
    const std::uint64_t only_this = std::uint64_t{1} << i;
    std::vector<std::int64_t> raws = this->random_valid_raws();
    const Message valid = this->message_from(raws);

    // The placeholder for a value without encoding: the raw value nearest to zero.
    const std::int64_t placeholder = std::clamp(std::int64_t{0}, signal.raw_min, signal.raw_max);
    std::vector<std::pair<double, std::int64_t>> beyond;  // physical value, raw sent
    if (signal.values.empty()) {
      for (const double step : {1.0, 2.0, 1e3}) {
        beyond.emplace_back(physical_of(signal, signal.raw_max) + step * signal.scale, signal.raw_max);
        beyond.emplace_back(physical_of(signal, signal.raw_min) - step * signal.scale, signal.raw_min);
      }
      if (signal.scale != 1.0 || signal.offset != 0.0) {
        beyond.emplace_back(std::numeric_limits<double>::infinity(), signal.raw_max);
        beyond.emplace_back(-std::numeric_limits<double>::infinity(), signal.raw_min);
      }
    }
    for (const auto& [physical, clamped_raw] : beyond) {
      Message msg = valid;
      if (!set_signal(msg, i, physical)) {
        continue;  // an integer field whose type is no wider than its limits: cannot be exceeded
      }
      const hal::protocol::PackedFrame packed = pack(msg, 7);
      EXPECT_EQ(packed.result.status, CodecStatus::saturated) << physical;
      EXPECT_EQ(packed.result.signal_mask, only_this) << physical;
      raws[i] = clamped_raw;
      EXPECT_EQ(as_frame(packed.data), reference_frame(*this->message_, raws, 7)) << physical;
    }

    std::vector<double> without_encoding;
    if (signal.scale != 1.0 || signal.offset != 0.0) {
      without_encoding.push_back(std::numeric_limits<double>::quiet_NaN());
    }
    if (!signal.values.empty()) {
      for (std::int64_t raw = signal.field_min(); raw <= signal.field_max(); ++raw) {
        if (signal.values.count(raw) == 0U) {
          without_encoding.push_back(static_cast<double>(raw));
        }
      }
    }
    for (const double physical : without_encoding) {
      Message msg = valid;
      ASSERT_TRUE(set_signal(msg, i, physical));
      const hal::protocol::PackedFrame packed = pack(msg, 7);
      EXPECT_EQ(packed.result.status, CodecStatus::invalid) << physical;
      EXPECT_EQ(packed.result.signal_mask, only_this) << physical;
      raws[i] = placeholder;
      EXPECT_EQ(as_frame(packed.data), reference_frame(*this->message_, raws, 7)) << physical;
    }
  }
}

TYPED_TEST_P(CodecConformance, UnpackFlagsRawValuesOutsideTheLimits) {
  using Message = typename TestFixture::MessageType;
  for (std::size_t i = 0; i < this->payload_.size(); ++i) {
    const DbcSignal& signal = *this->payload_[i];
    SCOPED_TRACE(std::string(Message::kName) + "." + signal.name);
    std::set<std::int64_t> bad;
    for (const std::int64_t raw : {signal.raw_min - 1, signal.raw_max + 1, signal.field_min(), signal.field_max()}) {
      if (raw >= signal.field_min() && raw <= signal.field_max() && !this->is_valid_raw(signal, raw)) {
        bad.insert(raw);
      }
    }
    for (const auto& [raw, name] : signal.values) {
      for (const std::int64_t neighbour : {raw - 1, raw + 1}) {
        if (neighbour >= signal.field_min() && neighbour <= signal.field_max() &&
            !this->is_valid_raw(signal, neighbour)) {
          bad.insert(neighbour);
        }
      }
    }
    const std::vector<std::int64_t> raws = this->random_valid_raws();
    for (const std::int64_t raw : bad) {
      Frame frame = reference_frame(*this->message_, raws, 3);
      put_raw(frame, signal, raw);
      const auto decoded = unpack<Message>(std::span<const std::uint8_t>(frame.data(), Message::kDlc));
      EXPECT_EQ(decoded.result.status, CodecStatus::out_of_range) << "raw " << raw;
      EXPECT_EQ(decoded.result.signal_mask, std::uint64_t{1} << i) << "raw " << raw;
      // Decoded anyway, for diagnostics (e.g. the value in a fault log).
      EXPECT_EQ(get_signal(decoded.msg, i), physical_of(signal, raw)) << "raw " << raw;
    }
  }
}

TYPED_TEST_P(CodecConformance, UnpackRejectsEveryOtherLength) {
  using Message = typename TestFixture::MessageType;
  const std::array<std::uint8_t, 9> bytes{};
  for (std::size_t length = 0; length <= bytes.size(); ++length) {
    const auto decoded = unpack<Message>(std::span<const std::uint8_t>(bytes.data(), length));
    if (length == Message::kDlc) {
      EXPECT_NE(decoded.result.status, CodecStatus::wrong_length);
    } else {
      EXPECT_EQ(decoded.result.status, CodecStatus::wrong_length) << "length " << length;
    }
  }
}

TYPED_TEST_P(CodecConformance, CounterAndCrcAreWhereTheDbcSaysAndUnusedBitsAreZero) {
  using Message = typename TestFixture::MessageType;
  const std::vector<unsigned> unused = this->unused_bits();
  hal::protocol::E2eReceiver receiver({Message::kE2eDataId, Message::kDlc, 1U, 0U});
  for (unsigned counter = 0; counter < 48U; ++counter) {
    const hal::protocol::PackedFrame packed =
        pack(this->message_from(this->random_valid_raws()), static_cast<std::uint8_t>(counter));
    const Frame frame = as_frame(packed.data);
    EXPECT_EQ(get_raw(frame, *this->message_->signal("E2eCounter")), counter % 16U);
    EXPECT_EQ(get_raw(frame, *this->message_->signal("E2eCrc")),
              reference_e2e_crc(Message::kE2eDataId, packed.payload()));
    for (const unsigned bit : unused) {
      EXPECT_EQ((static_cast<unsigned>(frame[bit / 8U]) >> (bit % 8U)) & 1U, 0U) << "unused bit " << bit;
    }
    const hal::protocol::E2eStatus status = receiver.check(packed.payload(), counter);
    EXPECT_EQ(status, counter == 0U ? hal::protocol::E2eStatus::initial : hal::protocol::E2eStatus::ok);
  }
}

REGISTER_TYPED_TEST_SUITE_P(CodecConformance, ConstantsAreTheDbcs, PackedFramesEqualTheBitByBitReference,
                            EveryGridValueSurvivesPackAndUnpack, PackRoundsToTheNearestGridValue,
                            PackClampsOutOfRangeValuesAndSaysSo, UnpackFlagsRawValuesOutsideTheLimits,
                            UnpackRejectsEveryOtherLength, CounterAndCrcAreWhereTheDbcSaysAndUnusedBitsAreZero);

struct MessageName {
  template <typename C>
  static std::string GetName(int /*index*/) {
    return std::string(C::Message::kName);
  }
};

using ExcavatorCases = CasesOf<ExcavatorDbc, hal::protocol::MessageTypes>::type;
using FeatureCases = CasesOf<FeaturesDbc, hal_protocol_test::features::MessageTypes>::type;
INSTANTIATE_TYPED_TEST_SUITE_P(ExcavatorDbc, CodecConformance, ExcavatorCases, MessageName);
INSTANTIATE_TYPED_TEST_SUITE_P(FeaturesDbc, CodecConformance, FeatureCases, MessageName);

// Not per message: the reader sees no message the generator left out (or the reverse).
TEST(CodecConformanceCatalogue, EveryDbcMessageIsGeneratedOnce) {
  for (const auto& [path, ids] : std::vector<std::pair<std::string, std::vector<std::uint32_t>>>{
           {EXCAVATOR_DBC_PATH, {hal::protocol::kMessageIds.begin(), hal::protocol::kMessageIds.end()}},
           {CODEC_FEATURES_DBC_PATH,
            {hal_protocol_test::features::kMessageIds.begin(), hal_protocol_test::features::kMessageIds.end()}}}) {
    std::vector<std::uint32_t> in_dbc;
    for (const DbcMessage& message : dbc_file(path).messages) {
      in_dbc.push_back(message.id);
    }
    EXPECT_EQ(ids, in_dbc) << path;
  }
  EXPECT_TRUE(hal::protocol::is_known_id(hal::protocol::CylinderCommand::kId));
  EXPECT_FALSE(hal::protocol::is_known_id(0x101U));
  EXPECT_FALSE(hal::protocol::is_known_id(hal::protocol::CylinderCommand::kId | 0x800U));
}

}  // namespace
