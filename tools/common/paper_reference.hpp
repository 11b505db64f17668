#pragma once
/// The paper's published results, ‖e_i‖₂/N for θ2, θ3, θ4 over N = 200 samples
/// (Andrade-Cetto & Koivo, "Simulations"), read from tools/common/paper_reference.toml, the
/// one place they are typed in, which is built into the program. Reference data to compare
/// against, not parameters of the controller. Start-up code (allocates, throws).
#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "firmware/config/dig_configuration.hpp"

namespace excavator::tools {

using ErrorNorms = std::array<double, 3>;

struct PaperReference {
  std::string citation;
  std::string section;
  std::size_t samples = 0;                                  ///< N
  std::map<std::string, ErrorNorms> error_norm_over_n_rad;  ///< scenario name -> θ2, θ3, θ4
};

/// The text of tools/common/paper_reference.toml as it was when the program was built.
std::string_view paper_reference_toml();

/// Parses that file's format. Throws std::runtime_error beginning with `source_name` when the
/// text is not TOML (with line and column), a key is missing or of the wrong type, a scenario
/// is not one of homogeneous, bilayered, free, a list has not exactly 3 finite positive
/// numbers, or `samples` is not a positive integer.
PaperReference parse_paper_reference(std::string_view toml_text, std::string_view source_name);

/// The built-in file, parsed on first use. Throws as parse_paper_reference would, which a
/// test of the build (tests/scenarios/paper_table_test.cpp) rules out.
const PaperReference& paper_reference();

/// The paper's ‖e_i‖₂/N for `scenario`; nullopt for free motion, which the paper gives no table for.
std::optional<ErrorNorms> paper_error_norm_over_n_rad(config::Scenario scenario);

}  // namespace excavator::tools
