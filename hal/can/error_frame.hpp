#pragma once
/// What a CAN controller reports about the bus, as SocketCAN error
/// frames carry it (linux/can/error.h, a stable kernel ABI).
///
/// The values are repeated here instead of including the Linux header so that error accounting
/// is the same code on every backend and can be unit-tested with the virtual bus on any host;
/// hal/can/linux/socket_can_bus.cpp checks at compile time that they equal the kernel's.
#include <array>
#include <cstddef>
#include <cstdint>

namespace hal::can {

/// Error classes: the bits of an error frame's identifier (CAN_ERR_*).
namespace error_class {
inline constexpr std::uint32_t kTxTimeout = 0x001U;        ///< CAN_ERR_TX_TIMEOUT
inline constexpr std::uint32_t kLostArbitration = 0x002U;  ///< CAN_ERR_LOSTARB, bit in data[0]
inline constexpr std::uint32_t kController = 0x004U;       ///< CAN_ERR_CRTL, details in data[1]
inline constexpr std::uint32_t kProtocol = 0x008U;         ///< CAN_ERR_PROT, type data[2], where data[3]
inline constexpr std::uint32_t kTransceiver = 0x010U;      ///< CAN_ERR_TRX, details in data[4]
inline constexpr std::uint32_t kNoAck = 0x020U;            ///< CAN_ERR_ACK: nobody acknowledged
inline constexpr std::uint32_t kBusOff = 0x040U;           ///< CAN_ERR_BUSOFF
inline constexpr std::uint32_t kBusError = 0x080U;         ///< CAN_ERR_BUSERROR
inline constexpr std::uint32_t kRestarted = 0x100U;        ///< CAN_ERR_RESTARTED: back after bus-off
inline constexpr std::uint32_t kErrorCounters = 0x200U;    ///< CAN_ERR_CNT: TX/RX counters in data[6], data[7]
/// Every class: what SocketCanBus subscribes to (CAN_ERR_MASK).
inline constexpr std::uint32_t kAll = 0x1FFFFFFFU;
}  // namespace error_class

/// Controller states in data[1] of a kController error frame (CAN_ERR_CRTL_*).
namespace controller_status {
inline constexpr std::uint8_t kRxOverflow = 0x01U;
inline constexpr std::uint8_t kTxOverflow = 0x02U;
inline constexpr std::uint8_t kRxWarning = 0x04U;
inline constexpr std::uint8_t kTxWarning = 0x08U;
inline constexpr std::uint8_t kRxPassive = 0x10U;
inline constexpr std::uint8_t kTxPassive = 0x20U;
inline constexpr std::uint8_t kBackToActive = 0x40U;  ///< CAN_ERR_CRTL_ACTIVE
}  // namespace controller_status

inline constexpr std::size_t kControllerStatusByte = 1;
inline constexpr std::size_t kTxErrorCounterByte = 6;
inline constexpr std::size_t kRxErrorCounterByte = 7;

/// One error frame: its classes (identifier without CAN_ERR_FLAG) and its 8 detail bytes.
struct CanErrorFrame {
  std::uint32_t classes = 0;
  std::array<std::uint8_t, 8> data{};
};

}  // namespace hal::can
