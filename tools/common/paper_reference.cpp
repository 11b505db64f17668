#include "tools/common/paper_reference.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "firmware/config/toml_library.hpp"

namespace excavator::tools {

namespace {

[[noreturn]] void fail(std::string_view source_name, const std::string& what) {
  throw std::runtime_error(std::string(source_name) + ": " + what);
}

std::string where(const toml::node& node) {
  const toml::source_region& r = node.source();
  return "line " + std::to_string(r.begin.line) + ": ";
}

ErrorNorms norms(std::string_view source_name, const std::string& key, const toml::node& node) {
  const toml::array* list = node.as_array();
  if (list == nullptr || list->size() != 3) {
    fail(source_name, where(node) + key + ": expected a list of 3 numbers (theta2, theta3, theta4)");
  }
  ErrorNorms out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const std::optional<double> v = (*list)[i].value<double>();
    if (!v || !std::isfinite(*v) || !(*v > 0.0)) {
      fail(source_name, where(node) + key + "[" + std::to_string(i) + "]: expected a finite positive number");
    }
    out[i] = *v;
  }
  return out;
}

}  // namespace

PaperReference parse_paper_reference(std::string_view toml_text, std::string_view source_name) {
  toml::table table;
  try {
    table = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << e.source().begin.line << ":" << e.source().begin.column << ": not valid TOML: " << e.description();
    fail(source_name, s.str());
  }
  PaperReference paper;
  const auto text = [&](const char* key) {
    const std::optional<std::string> v = table[key].value<std::string>();
    if (!v) fail(source_name, std::string(key) + ": expected a string");
    return *v;
  };
  paper.citation = text("citation");
  paper.section = text("section");
  const toml::node* samples = table.get("samples");
  const std::optional<std::int64_t> n =
      samples != nullptr && samples->is_integer() ? samples->value<std::int64_t>() : std::nullopt;
  if (!n || *n <= 0) fail(source_name, "samples: expected a positive integer (N)");
  paper.samples = static_cast<std::size_t>(*n);

  const toml::table* per_scenario = table["error_norm_over_n_rad"].as_table();
  if (per_scenario == nullptr) fail(source_name, "error_norm_over_n_rad: expected a table of scenarios");
  for (const auto& [name, node] : *per_scenario) {
    const std::string scenario(name.str());
    config::Scenario known{};
    if (!config::parse_scenario(scenario.c_str(), known)) {
      fail(source_name,
           where(node) + "error_norm_over_n_rad." + scenario + ": not a scenario (homogeneous, bilayered or free)");
    }
    paper.error_norm_over_n_rad[scenario] = norms(source_name, "error_norm_over_n_rad." + scenario, node);
  }
  return paper;
}

const PaperReference& paper_reference() {
  static const PaperReference paper =
      parse_paper_reference(paper_reference_toml(), "tools/common/paper_reference.toml (built in)");
  return paper;
}

std::optional<ErrorNorms> paper_error_norm_over_n_rad(config::Scenario scenario) {
  const PaperReference& paper = paper_reference();
  const auto found = paper.error_norm_over_n_rad.find(config::to_string(scenario));
  if (found == paper.error_norm_over_n_rad.end()) return std::nullopt;
  return found->second;
}

}  // namespace excavator::tools
