#include "tools/teleop/keyboard_joystick.hpp"

#include <algorithm>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <stdexcept>
#include <termios.h>
#include <unistd.h>

namespace excavator::teleop {

static_assert(sizeof(termios) <= 64, "the saved terminal mode must fit its storage");

KeyboardJoystick::KeyboardJoystick(const std::string& terminal) {
  fd_ = ::open(terminal.c_str(), O_RDONLY | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0)
    throw std::runtime_error(terminal + ": cannot open the terminal for --keyboard (" + std::strerror(errno) + ")");
  termios mode{};
  if (::tcgetattr(fd_, &mode) != 0) {
    ::close(fd_);
    throw std::runtime_error(terminal + ": not a terminal; --keyboard needs one (use --operator FILE otherwise)");
  }
  std::memcpy(saved_mode_.data(), &mode, sizeof(mode));
  mode.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);  // every key at once, not echoed
  mode.c_cc[VMIN] = 0;
  mode.c_cc[VTIME] = 0;
  ::tcsetattr(fd_, TCSANOW, &mode);
  reader_ = std::thread([this] { read_keys(); });
}

KeyboardJoystick::~KeyboardJoystick() {
  stop_ = true;
  if (reader_.joinable()) reader_.join();
  termios mode{};
  std::memcpy(&mode, saved_mode_.data(), sizeof(mode));
  ::tcsetattr(fd_, TCSANOW, &mode);
  ::close(fd_);
}

bool KeyboardJoystick::apply_key(char key, std::array<int, 3>& quarters) {
  const auto move = [&quarters](std::size_t joint, int step) {
    quarters[joint] = std::clamp(quarters[joint] + step, -4, 4);
  };
  switch (key) {
    case 'w': move(0, 1); break;
    case 's': move(0, -1); break;
    case 'e': move(1, 1); break;
    case 'd': move(1, -1); break;
    case 'r': move(2, 1); break;
    case 'f': move(2, -1); break;
    case ' ': quarters = {0, 0, 0}; break;
    case 'q':
    case '\n':
    case '\r': quarters = {0, 0, 0}; return true;
    default: break;  // any other key does nothing
  }
  return false;
}

void KeyboardJoystick::read_keys() {
  std::array<int, 3> quarters{0, 0, 0};
  while (!stop_ && !ended_) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;  // 50 ms: a stop request is seen soon
    char key = 0;
    if (::read(fd_, &key, 1) != 1) continue;
    const bool end = apply_key(key, quarters);
    for (std::size_t j = 0; j < 3; ++j) quarters_[j] = quarters[j];
    if (end) ended_ = true;
  }
}

model::JointVector KeyboardJoystick::deflection_at(double /*t_s*/) {
  return {quarters_[0] / 4.0, quarters_[1] / 4.0, quarters_[2] / 4.0};
}

bool KeyboardJoystick::ended_at(double t_s) const { return ended_ || t_s >= kMaxOperatorScript_s; }

}  // namespace excavator::teleop
