#pragma once
/// The arithmetic that every generated codec shares.
///
/// The DBC generator (hal/codegen/dbc_codegen.py) emits only constants and calls to the
/// functions below (the result types are in codec_result.hpp): all logic that can go wrong
/// (rounding, clamping, sign extension, byte order) lives here once, hand-written and tested.
/// Everything is constexpr or inline, allocates nothing and never throws, so it is safe on the 1 ms
/// hot path.
///
/// Bit numbering follows the DBC: a frame is 8 bytes, bit b is bit (b % 8) of byte (b / 8).
/// Intel (little-endian, "@1") signals are fields of the little-endian 64-bit frame word;
/// Motorola (big-endian, "@0") signals are fields of the big-endian 64-bit frame word. The
/// generator turns each DBC start bit into a shift in the matching word.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "hal/protocol/codec_result.hpp"

namespace hal::protocol {

/// A raw field value together with how it was obtained.
struct RawEncoding {
  std::int64_t raw;
  SignalStatus status;
};

/// Mask with the low `length` bits set; length 0..64. O(1).
[[nodiscard]] constexpr std::uint64_t low_bit_mask(unsigned length) noexcept {
  return length >= 64U ? ~std::uint64_t{0} : (std::uint64_t{1} << length) - 1U;
}

/// The raw value nearest to zero within [raw_min, raw_max]: the placeholder for invalid input.
[[nodiscard]] constexpr std::int64_t raw_nearest_zero(std::int64_t raw_min, std::int64_t raw_max) noexcept {
  if (raw_min > 0) {
    return raw_min;
  }
  if (raw_max < 0) {
    return raw_max;
  }
  return 0;
}

/// Physical value -> raw field value: raw = round((physical - offset) / scale), half away from
/// zero, clamped to [raw_min, raw_max]. Clamping reports `saturated` (also for +-inf); NaN
/// reports `invalid` and yields raw_nearest_zero(). Preconditions (guaranteed by the
/// generator): scale > 0, raw_min <= raw_max, |raw_min|, |raw_max| < 2^53. O(1), no allocation.
[[nodiscard]] inline RawEncoding encode_scaled(double physical, double scale, double offset, std::int64_t raw_min,
                                               std::int64_t raw_max) noexcept {
  if (std::isnan(physical)) {
    return {raw_nearest_zero(raw_min, raw_max), SignalStatus::invalid};
  }
  // Division, not multiplication by 1/scale: for physical = raw * scale + offset this
  // recovers raw to well within +-0.5 even when scale (e.g. 1e-5) is not a binary fraction.
  const double rounded = std::round((physical - offset) / scale);
  if (rounded > static_cast<double>(raw_max)) {
    return {raw_max, SignalStatus::saturated};
  }
  if (rounded < static_cast<double>(raw_min)) {
    return {raw_min, SignalStatus::saturated};
  }
  return {static_cast<std::int64_t>(rounded), SignalStatus::ok};
}

/// Unsigned integer signal (scale 1, offset 0): clamps to [raw_min, raw_max], reports
/// `saturated` when it had to. Precondition: raw_max < 2^63. O(1).
[[nodiscard]] constexpr RawEncoding encode_unsigned(std::uint64_t value, std::uint64_t raw_min,
                                                    std::uint64_t raw_max) noexcept {
  if (value > raw_max) {
    return {static_cast<std::int64_t>(raw_max), SignalStatus::saturated};
  }
  if (value < raw_min) {
    return {static_cast<std::int64_t>(raw_min), SignalStatus::saturated};
  }
  return {static_cast<std::int64_t>(value), SignalStatus::ok};
}

/// Signed integer signal (scale 1, offset 0): clamps to [raw_min, raw_max]. O(1).
[[nodiscard]] constexpr RawEncoding encode_signed(std::int64_t value, std::int64_t raw_min,
                                                  std::int64_t raw_max) noexcept {
  if (value > raw_max) {
    return {raw_max, SignalStatus::saturated};
  }
  if (value < raw_min) {
    return {raw_min, SignalStatus::saturated};
  }
  return {value, SignalStatus::ok};
}

/// Enum signal: a value listed in the DBC VAL_ table (`listed`) within [raw_min, raw_max] is
/// written as is; anything else is `invalid` and yields raw_nearest_zero(). O(1).
[[nodiscard]] constexpr RawEncoding encode_enum(std::int64_t value, bool listed, std::int64_t raw_min,
                                                std::int64_t raw_max) noexcept {
  if (!listed || value < raw_min || value > raw_max) {
    return {raw_nearest_zero(raw_min, raw_max), SignalStatus::invalid};
  }
  return {value, SignalStatus::ok};
}

/// Raw -> physical: raw * scale + offset. Deterministic across targets only with
/// -ffp-contract=off (no fused multiply-add), which the project sets. O(1).
[[nodiscard]] constexpr double decode_scaled(std::int64_t raw, double scale, double offset) noexcept {
  return static_cast<double>(raw) * scale + offset;
}

/// Range check of a received raw value against the DBC limits. O(1).
[[nodiscard]] constexpr SignalStatus check_raw(std::int64_t raw, std::int64_t raw_min, std::int64_t raw_max) noexcept {
  return (raw < raw_min || raw > raw_max) ? SignalStatus::out_of_range : SignalStatus::ok;
}

/// Unsigned variant of check_raw(). O(1).
[[nodiscard]] constexpr SignalStatus check_raw_unsigned(std::uint64_t raw, std::uint64_t raw_min,
                                                        std::uint64_t raw_max) noexcept {
  return (raw < raw_min || raw > raw_max) ? SignalStatus::out_of_range : SignalStatus::ok;
}

/// ORs the low `length` bits of `raw` (two's complement for negative values) into `word` at
/// `shift`. Precondition: 1 <= length, shift + length <= 64. O(1).
[[nodiscard]] constexpr std::uint64_t insert_field(std::uint64_t word, std::int64_t raw, unsigned shift,
                                                   unsigned length) noexcept {
  // int64 -> uint64 is defined as modulo 2^64, so negative raw values become two's complement.
  return word | ((static_cast<std::uint64_t>(raw) & low_bit_mask(length)) << shift);
}

/// Reads an unsigned field. Precondition: shift + length <= 64, length >= 1. O(1).
[[nodiscard]] constexpr std::uint64_t extract_unsigned(std::uint64_t word, unsigned shift, unsigned length) noexcept {
  return (word >> shift) & low_bit_mask(length);
}

/// Reads a two's complement field and sign-extends it to 64 bits. Same preconditions. O(1).
[[nodiscard]] constexpr std::int64_t extract_signed(std::uint64_t word, unsigned shift, unsigned length) noexcept {
  const std::uint64_t field = extract_unsigned(word, shift, length);
  const std::uint64_t sign_bit = std::uint64_t{1} << (length - 1U);
  // Filling the high bits and converting uint64 -> int64 is defined (modulo 2^64) in C++20;
  // no signed overflow or shift of a negative value is involved.
  const std::uint64_t extended = (field & sign_bit) != 0U ? (field | ~low_bit_mask(length)) : field;
  return static_cast<std::int64_t>(extended);
}

/// Little-endian frame word: byte i occupies bits 8i..8i+7; bytes beyond 8 are ignored,
/// missing bytes read as 0. O(size), at most 8 iterations.
[[nodiscard]] constexpr std::uint64_t load_le_word(std::span<const std::uint8_t> bytes) noexcept {
  std::uint64_t word = 0;
  const std::size_t count = bytes.size() < 8U ? bytes.size() : 8U;
  for (std::size_t i = 0; i < count; ++i) {
    word |= std::uint64_t{bytes[i]} << (8U * i);
  }
  return word;
}

/// Big-endian frame word: byte i occupies bits 56-8i..63-8i. Same conventions. O(size).
[[nodiscard]] constexpr std::uint64_t load_be_word(std::span<const std::uint8_t> bytes) noexcept {
  std::uint64_t word = 0;
  const std::size_t count = bytes.size() < 8U ? bytes.size() : 8U;
  for (std::size_t i = 0; i < count; ++i) {
    word |= std::uint64_t{bytes[i]} << (56U - 8U * i);
  }
  return word;
}

/// Writes all 8 frame bytes from the little-endian word `le` ORed with the big-endian word `be`
/// (signals of the two byte orders never overlap). O(1).
constexpr void store_frame_words(std::uint64_t le, std::uint64_t be, std::span<std::uint8_t, 8> frame) noexcept {
  for (std::size_t i = 0; i < 8U; ++i) {
    frame[i] = static_cast<std::uint8_t>(((le >> (8U * i)) | (be >> (56U - 8U * i))) & 0xFFU);
  }
}

/// Assigns a physical value to an integer field if it is finite, integral and representable;
/// returns false (field untouched) otherwise. For name-based access (tools, tests), not the
/// hot path. O(1).
template <typename Integer>
[[nodiscard]] bool assign_integral(Integer& field, double value) noexcept {
  if (!std::isfinite(value) || std::trunc(value) != value) {
    return false;
  }
  // Both bounds are exact in double: min() is 0 or -2^digits, and the upper bound is the power
  // of two one past max() (max() itself would round up for 64-bit types).
  const double upper_exclusive = std::ldexp(1.0, std::numeric_limits<Integer>::digits);
  if (value < static_cast<double>(std::numeric_limits<Integer>::min()) || value >= upper_exclusive) {
    return false;
  }
  field = static_cast<Integer>(value);
  return true;
}

}  // namespace hal::protocol
