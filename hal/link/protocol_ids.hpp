#pragma once
/// Which identifiers each side listens to. Each side's receive filter covers the whole ID
/// block its peer transmits in (plant data 0x180–0x1FF, commands 0x080–0x17F, status
/// 0x700–0x7FF) rather than only the IDs it expects, so that a frame with an unexpected
/// ("foreign") identifier in those blocks reaches the link and is rejected and counted
/// instead of vanishing in the kernel filter. IDs outside the blocks are another
/// subsystem's traffic and are filtered out.
#include <array>
#include <cstdint>
#include <span>

namespace hal::link {

struct IdBlock {
  std::uint16_t first;
  std::uint16_t last;
};

inline constexpr std::array<IdBlock, 2> kControllerListensTo{{{0x180, 0x1FF}, {0x700, 0x7FF}}};
inline constexpr std::array<IdBlock, 2> kPlantListensTo{{{0x080, 0x17F}, {0x700, 0x7FF}}};

/// True if `id` lies in one of `blocks`.
constexpr bool in_blocks(std::span<const IdBlock> blocks, std::uint16_t id) {
  for (const IdBlock& b : blocks) {
    if (id >= b.first && id <= b.last) return true;
  }
  return false;
}

/// Largest number of identifiers a listening set can hold.
inline constexpr std::size_t kMaxListenedIds = 512;

}  // namespace hal::link
