// Small JSON writing helpers for the summaries: escaped strings, and numbers with null for what is undefined.
#pragma once

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace sheetflow {

// A JSON string literal: quotes, back-slashes and control characters escaped.
inline std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char code[8];
      std::snprintf(code, sizeof code, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(ch)));
      out += code;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

// A JSON number with 10 significant digits, or null when not finite (JSON has no NaN).
inline std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

}  // namespace sheetflow
