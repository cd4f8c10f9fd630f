// Strict TOML table reading for the case reader.
#include "sheetflow/io/toml_table_reader.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "sheetflow/shape/composite_shape.hpp"

namespace sheetflow {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  // Rows i-2, i-1 and i of the optimal-string-alignment table.
  std::vector<std::size_t> before(b.size() + 1), previous(b.size() + 1), row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    before.swap(previous);
    previous.swap(row);
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      row[j] = std::min({previous[j] + 1, row[j - 1] + 1, previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) row[j] = std::min(row[j], before[j - 2] + 1);
    }
  }
  return row[b.size()];
}

TomlTableReader::TomlTableReader(const toml::table& table, std::string path, std::string file)
    : table_(&table), path_(std::move(path)), file_(std::move(file)) {}

std::string TomlTableReader::where(const std::string& key) const {
  std::ostringstream m;
  m << file_;
  const toml::node* n = table_->get(key);
  const auto& src = n ? n->source() : table_->source();
  if (src.begin.line > 0) m << ":" << src.begin.line;
  m << ": `" << full_key(key) << "`";
  return m.str();
}

void TomlTableReader::fail(const std::string& key, const std::string& what) const {
  throw CaseError(where(key) + ": " + what);
}

void TomlTableReader::require(bool ok, const std::string& key, const std::string& what) const {
  if (!ok) fail(key, what);
}

void TomlTableReader::forbid(const std::string& key, const std::string& why) {
  if (lookup(key)) fail(key, why);
}

const toml::node* TomlTableReader::lookup(const std::string& key) {
  asked_.insert(key);
  return table_->get(key);
}

std::optional<double> TomlTableReader::number(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  if (n->is_floating_point()) {
    const double v = n->as_floating_point()->get();
    if (!std::isfinite(v)) fail(key, "must be a finite number (TOML's inf and nan are not allowed)");
    return v;
  }
  if (n->is_integer()) return static_cast<double>(n->as_integer()->get());
  std::ostringstream m;
  m << "expected a number, got a " << n->type();
  fail(key, m.str());
}

double TomlTableReader::required_number(const std::string& key) {
  const auto v = number(key);
  if (!v) fail(key, "missing required number");
  return *v;
}

std::optional<std::int64_t> TomlTableReader::integer(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  if (!n->is_integer()) fail(key, "expected an integer");
  return n->as_integer()->get();
}

std::optional<std::string> TomlTableReader::string(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  if (!n->is_string()) fail(key, "expected a string (in quotes)");
  return n->as_string()->get();
}

std::optional<bool> TomlTableReader::boolean(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  if (!n->is_boolean()) fail(key, "expected true or false");
  return n->as_boolean()->get();
}

std::optional<Vec3> TomlTableReader::vec3(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail(key, "expected an array of three numbers, e.g. [0.0, 0.0, -9.81]");
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    const toml::node& e = *a->get(static_cast<std::size_t>(i));
    if (e.is_floating_point()) v[i] = e.as_floating_point()->get();
    else if (e.is_integer()) v[i] = static_cast<double>(e.as_integer()->get());
    else fail(key, "expected an array of three numbers");
  }
  if (!is_finite(v)) fail(key, "must be three finite numbers (TOML's inf and nan are not allowed)");
  return v;
}

std::optional<double> TomlTableReader::angle(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  if (n->is_string()) {
    try {
      return parse_angle(n->as_string()->get());
    } catch (const std::invalid_argument& e) {
      fail(key, e.what());
    }
  }
  return number(key);
}

std::optional<std::string> TomlTableReader::choice(const std::string& key, const std::vector<std::string>& choices) {
  auto s = string(key);
  if (s && std::find(choices.begin(), choices.end(), *s) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
    fail(key, "\"" + *s + "\" is not one of " + list);
  }
  return s;
}

std::optional<TomlTableReader> TomlTableReader::table(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  if (!n->is_table()) fail(key, "expected a table ([" + full_key(key) + "])");
  return TomlTableReader(*n->as_table(), full_key(key), file_);
}

const toml::array* TomlTableReader::array(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return nullptr;
  if (!n->is_array()) fail(key, "expected an array, e.g. [1, 2, 3]");
  return n->as_array();
}

std::vector<TomlTableReader> TomlTableReader::array_of_tables(const std::string& key) {
  std::vector<TomlTableReader> out;
  const toml::node* n = lookup(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (a && a->empty()) return out;
  if (!a || !a->is_array_of_tables()) fail(key, "expected an array of tables ([[" + full_key(key) + "]])");
  for (std::size_t i = 0; i < a->size(); ++i) {
    out.emplace_back(*a->get(i)->as_table(), full_key(key) + "[" + std::to_string(i) + "]", file_);
  }
  return out;
}

void TomlTableReader::finish() const {
  for (auto&& [k, v] : *table_) {
    const std::string key(k.str());
    if (asked_.count(key)) continue;
    std::string best;
    std::size_t best_d = 4;
    for (const auto& known : asked_) {
      const std::size_t d = edit_distance(key, known);
      if (d < best_d) {
        best_d = d;
        best = known;
      }
    }
    std::string msg = "unknown key";
    if (!best.empty()) msg += "; did you mean `" + full_key(best) + "`?";
    else {
      msg += "; known keys here: ";
      bool first = true;
      for (const auto& known : asked_) {
        msg += (first ? "" : ", ") + known;
        first = false;
      }
    }
    fail(key, msg);
  }
}

}  // namespace sheetflow
