// Dotted-key access into a case's TOML tables and arrays.
#include "sheetflow/io/case_overrides.hpp"

#include <charconv>
#include <optional>
#include <stdexcept>

namespace sheetflow {

namespace {

// A segment that indexes an array: digits only.
std::optional<std::size_t> index_of(const std::string& segment) {
  std::size_t i = 0;
  const auto [end, ec] = std::from_chars(segment.data(), segment.data() + segment.size(), i);
  if (ec != std::errc{} || end != segment.data() + segment.size()) return std::nullopt;
  return i;
}

std::string joined(const std::vector<std::string>& parts, std::size_t n) {
  std::string s;
  for (std::size_t k = 0; k < n; ++k) {
    if (k) s += '.';
    s += parts[k];
  }
  return s;
}

// Element `segment` of `array`, refused unless it exists.
toml::node& element(toml::array& array, const std::vector<std::string>& parts, std::size_t k) {
  const auto i = index_of(parts[k]);
  if (!i)
    throw std::invalid_argument("`" + joined(parts, k) + "` is a list: the next part of the key must be an index " +
                                "(0, 1, ...), not `" + parts[k] + "`");
  if (*i >= array.size())
    throw std::invalid_argument("`" + joined(parts, k) + "` has " + std::to_string(array.size()) +
                                " element(s): there is no index " + parts[k] + " to set");
  return *array.get(*i);
}

}  // namespace

std::vector<std::string> split_case_key(const std::string& dotted) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (;;) {
    const std::size_t dot = dotted.find('.', from);
    parts.push_back(dotted.substr(from, dot == std::string::npos ? std::string::npos : dot - from));
    if (parts.back().empty())
      throw std::invalid_argument("`" + dotted + "` is not a dotted key such as \"material.friction\" (empty part)");
    if (dot == std::string::npos) return parts;
    from = dot + 1;
  }
}

void set_case_key(toml::table& root, const std::string& dotted, const toml::node& value) {
  const std::vector<std::string> parts = split_case_key(dotted);
  toml::node* here = &root;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    toml::node* next = nullptr;
    if (toml::table* t = here->as_table()) {
      next = t->get(parts[k]);
      if (!next) next = &t->insert(parts[k], toml::table{}).first->second;
    } else if (toml::array* a = here->as_array()) {
      next = &element(*a, parts, k);
    }
    if (!next || (!next->is_table() && !next->is_array()))
      throw std::invalid_argument("`" + joined(parts, k + 1) + "` is a single value in the base case, not a table " +
                                  "or list: `" + dotted + "` cannot be set inside it");
    here = next;
  }
  const std::string& last = parts.back();
  value.visit([&](const auto& v) {
    if (toml::table* t = here->as_table()) {
      t->insert_or_assign(last, v);
    } else {
      toml::array& a = *here->as_array();
      (void)element(a, parts, parts.size() - 1);
      a.replace(a.cbegin() + static_cast<std::ptrdiff_t>(*index_of(last)), v);
    }
  });
}

const toml::node* find_case_key(const toml::table& root, const std::string& dotted) {
  const toml::node* here = &root;
  for (const std::string& part : split_case_key(dotted)) {
    if (const toml::table* t = here->as_table())
      here = t->get(part);
    else if (const toml::array* a = here->as_array())
      here = index_of(part) ? a->get(*index_of(part)) : nullptr;
    else
      return nullptr;
    if (!here) return nullptr;
  }
  return here;
}

}  // namespace sheetflow
