// tests/hal_protocol/dbc_reader.cpp
#include "dbc_reader.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace hal_protocol_test {
namespace {

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

double to_double(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

DbcMessage* find_by_id(DbcFile& dbc, std::uint32_t id) {
  for (DbcMessage& message : dbc.messages) {
    if (message.id == id) {
      return &message;
    }
  }
  return nullptr;
}

// Raw limit for a physical limit; the DBC must put it on the resolution grid.
std::int64_t raw_limit(double limit, const DbcSignal& signal, const std::string& path) {
  const double raw = (limit - signal.offset) / signal.scale;
  const double rounded = std::round(raw);
  if (std::fabs(raw - rounded) > 1e-6) {
    fail(path, signal.line, signal.name + ": limit is not on the offset + k * scale grid");
  }
  return static_cast<std::int64_t>(rounded);
}

}  // namespace

std::int64_t DbcSignal::field_min() const { return is_signed ? -(std::int64_t{1} << (length - 1U)) : 0; }

std::int64_t DbcSignal::field_max() const {
  return is_signed ? (std::int64_t{1} << (length - 1U)) - 1
                   : static_cast<std::int64_t>((std::uint64_t{1} << length) - 1U);
}

std::vector<const DbcSignal*> DbcMessage::payload() const {
  std::vector<const DbcSignal*> result;
  for (const DbcSignal& signal : signals) {
    if (!signal.is_e2e()) {
      result.push_back(&signal);
    }
  }
  return result;
}

const DbcSignal* DbcMessage::signal(const std::string& signal_name) const {
  for (const DbcSignal& signal : signals) {
    if (signal.name == signal_name) {
      return &signal;
    }
  }
  return nullptr;
}

const DbcMessage* DbcFile::message(const std::string& name) const {
  for (const DbcMessage& message : messages) {
    if (message.name == name) {
      return &message;
    }
  }
  return nullptr;
}

DbcFile read_dbc(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(path + ": cannot open");
  }
  DbcFile dbc;
  dbc.path = path;
  static const std::regex message_re(R"re(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)\s*$)re");
  static const std::regex signal_re(R"re(^SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*)re"
                                    R"re(\[([^|]+)\|([^\]]+)\]\s*"([^"]*)"\s*(.*)$)re");
  static const std::regex attribute_re(R"re(^BA_\s+"(\w+)"\s+BO_\s+(\d+)\s+(-?\d+)\s*;\s*$)re");
  static const std::regex value_table_re(R"re(^VAL_\s+(\d+)\s+(\w+)\s+(.*);\s*$)re");
  static const std::regex value_entry_re(R"re((-?\d+)\s+"([^"]*)")re");

  std::string text;
  int line = 0;
  DbcMessage* current = nullptr;
  while (std::getline(in, text)) {
    ++line;
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string::npos) {
      continue;
    }
    const std::string trimmed = text.substr(first);
    std::smatch m;
    if (trimmed.rfind("BO_ ", 0) == 0) {
      if (!std::regex_match(trimmed, m, message_re)) {
        fail(path, line, "unreadable BO_ line");
      }
      DbcMessage message;
      message.id = static_cast<std::uint32_t>(std::stoul(m[1]));
      message.name = m[2];
      message.dlc = std::stoul(m[3]);
      message.sender = m[4];
      dbc.messages.push_back(message);
      current = &dbc.messages.back();
    } else if (trimmed.rfind("SG_ ", 0) == 0) {
      if (current == nullptr || !std::regex_match(trimmed, m, signal_re)) {
        fail(path, line, "unreadable SG_ line (or SG_ before BO_)");
      }
      DbcSignal signal;
      signal.line = line;
      signal.name = m[1];
      signal.start = static_cast<unsigned>(std::stoul(m[2]));
      signal.length = static_cast<unsigned>(std::stoul(m[3]));
      signal.little_endian = m[4] == "1";
      signal.is_signed = m[5] == "-";
      signal.scale = to_double(m[6]);
      signal.offset = to_double(m[7]);
      signal.minimum = to_double(m[8]);
      signal.maximum = to_double(m[9]);
      signal.unit = m[10];
      std::string receivers = m[11];
      for (char& c : receivers) {
        if (c == ',') {
          c = ' ';
        }
      }
      std::istringstream names(receivers);
      for (std::string node; names >> node;) {
        signal.receivers.push_back(node);
      }
      if (signal.minimum == 0.0 && signal.maximum == 0.0) {
        signal.raw_min = signal.field_min();
        signal.raw_max = signal.field_max();
      } else {
        signal.raw_min = raw_limit(signal.minimum, signal, path);
        signal.raw_max = raw_limit(signal.maximum, signal, path);
      }
      current->signals.push_back(signal);
    } else if (trimmed.rfind("BA_ ", 0) == 0) {
      if (!std::regex_match(trimmed, m, attribute_re)) {
        continue;  // network or other attributes: not needed here
      }
      DbcMessage* message = find_by_id(dbc, static_cast<std::uint32_t>(std::stoul(m[2])));
      if (message == nullptr) {
        fail(path, line, "BA_ for an unknown message");
      }
      message->attributes[m[1]] = std::stol(m[3]);
      if (m[1] == "GenMsgCycleTime") {
        message->cycle_time_ms = std::stol(m[3]);
      } else if (m[1] == "E2EDataID") {
        message->e2e_data_id = std::stol(m[3]);
      }
    } else if (trimmed.rfind("VAL_ ", 0) == 0) {
      if (!std::regex_match(trimmed, m, value_table_re)) {
        fail(path, line, "unreadable VAL_ line");
      }
      DbcMessage* message = find_by_id(dbc, static_cast<std::uint32_t>(std::stoul(m[1])));
      if (message == nullptr) {
        fail(path, line, "VAL_ for an unknown message");
      }
      DbcSignal* signal = nullptr;
      for (DbcSignal& candidate : message->signals) {
        if (candidate.name == m[2]) {
          signal = &candidate;
        }
      }
      if (signal == nullptr) {
        fail(path, line, "VAL_ for an unknown signal");
      }
      const std::string entries = m[3];
      for (std::sregex_iterator it(entries.begin(), entries.end(), value_entry_re), end; it != end; ++it) {
        signal->values[std::stoll((*it)[1])] = (*it)[2];
      }
    } else {
      current = trimmed.rfind("SG_", 0) == 0 ? current : nullptr;
    }
  }
  return dbc;
}

}  // namespace hal_protocol_test
