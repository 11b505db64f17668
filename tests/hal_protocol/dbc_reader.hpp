#pragma once
/// A deliberately small, independent DBC reader for tests.
///
/// It shares no code with the generator (hal/codegen/dbc_codegen.py): it reads the BO_, SG_,
/// BA_ ... BO_ and VAL_ lines of a DBC by itself, so that a test that
/// compares the generated codec against it catches a generator bug instead of repeating it.
/// Limitation, on purpose: every statement it reads must sit on one line (true for the
/// project's DBCs); everything else in the file is skipped.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace hal_protocol_test {

struct DbcSignal {
  std::string name;
  unsigned start = 0;
  unsigned length = 0;
  bool little_endian = true;
  bool is_signed = false;
  double scale = 1.0;  // strtod() of the DBC text
  double offset = 0.0;
  double minimum = 0.0;
  double maximum = 0.0;
  std::string unit;
  std::vector<std::string> receivers;
  std::map<std::int64_t, std::string> values;  // VAL_ table, empty if none
  // Limits in raw units: [min|max] mapped through (x - offset) / scale, or the whole field
  // for the "no limits" convention [0|0].
  std::int64_t raw_min = 0;
  std::int64_t raw_max = 0;
  int line = 0;

  [[nodiscard]] std::int64_t field_min() const;
  [[nodiscard]] std::int64_t field_max() const;
  [[nodiscard]] bool is_e2e() const { return name == "E2eCrc" || name == "E2eCounter"; }
};

struct DbcMessage {
  std::uint32_t id = 0;
  std::string name;
  std::size_t dlc = 0;
  std::string sender;
  std::vector<DbcSignal> signals;  // file order, E2E signals included
  long cycle_time_ms = -1;         // -1: attribute missing
  long e2e_data_id = -1;
  /// Every integer BO_ attribute of this message (BA_ "name" BO_ id value;), enums as index.
  std::map<std::string, long> attributes;

  /// Payload signals (all but E2eCrc / E2eCounter) in file order.
  [[nodiscard]] std::vector<const DbcSignal*> payload() const;
  [[nodiscard]] const DbcSignal* signal(const std::string& signal_name) const;
};

struct DbcFile {
  std::string path;
  std::vector<DbcMessage> messages;

  [[nodiscard]] const DbcMessage* message(const std::string& name) const;
};

/// Reads `path`; throws std::runtime_error("path:line: ...") on a line it cannot read.
[[nodiscard]] DbcFile read_dbc(const std::string& path);

}  // namespace hal_protocol_test
