// Strict reading of one TOML table: typed getters that name the key on error, and a final check that
// rejects every key nobody asked for (with a "did you mean" suggestion).
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "sheetflow/math/vec3.hpp"

namespace sheetflow {

// A case-file error; the message names the file, line and key and says what to change.
class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TomlTableReader {
 public:
  TomlTableReader(const toml::table& table, std::string path, std::string file);

  std::optional<double> number(const std::string& key);
  double number(const std::string& key, double fallback) { return number(key).value_or(fallback); }
  double required_number(const std::string& key);
  std::optional<std::int64_t> integer(const std::string& key);
  std::optional<std::string> string(const std::string& key);
  std::optional<bool> boolean(const std::string& key);
  std::optional<Vec3> vec3(const std::string& key);
  // An angle as a number (radians) or a string such as "0.625pi".
  std::optional<double> angle(const std::string& key);
  // One of `choices`; names them in the error.
  std::optional<std::string> choice(const std::string& key, const std::vector<std::string>& choices);
  std::optional<TomlTableReader> table(const std::string& key);
  // A plain array (elements read by the caller); nullptr if absent.
  const toml::array* array(const std::string& key);
  std::vector<TomlTableReader> array_of_tables(const std::string& key);

  // A key that does not apply in this context: refused with `why` if present.
  void forbid(const std::string& key, const std::string& why);
  // Range checks that throw a CaseError naming the key.
  void require(bool ok, const std::string& key, const std::string& what) const;
  // Throws on any key present in the table but never asked for.
  void finish() const;

  std::string full_key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  std::string where(const std::string& key) const;

 private:
  const toml::node* lookup(const std::string& key);
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  const toml::table* table_;
  std::string path_, file_;
  std::set<std::string> asked_;
};

// Edit distance counting insertions, deletions, substitutions and swaps of adjacent characters (optimal
// string alignment), for suggestions: `titel` is one edit from `title`.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace sheetflow
