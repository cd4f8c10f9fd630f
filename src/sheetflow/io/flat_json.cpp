// A small recursive-descent JSON reader that keeps only the scalar leaves.
#include "sheetflow/io/flat_json.hpp"

#include <cctype>
#include <stdexcept>

namespace sheetflow {

namespace {

class Reader {
 public:
  Reader(const std::string& text, const std::string& source) : s_(text), source_(source) {}

  void document(std::vector<std::pair<std::string, std::string>>& out) {
    value("", out);
    space();
    if (i_ != s_.size()) fail("text after the end of the document");
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(source_ + ": not valid JSON at byte " + std::to_string(i_) + ": " + what);
  }
  void space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool take(char c) {
    space();
    if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
    return false;
  }
  void expect(char c) {
    if (!take(c)) fail(std::string("expected '") + c + "'");
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "_" + key;
  }

  void value(const std::string& path, std::vector<std::pair<std::string, std::string>>& out) {
    space();
    if (i_ >= s_.size()) fail("unexpected end");
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      if (take('}')) return;
      do {
        space();
        const std::string key = string();
        expect(':');
        value(join(path, key), out);
      } while (take(','));
      expect('}');
    } else if (c == '[') {
      ++i_;
      if (take(']')) return;
      std::size_t k = 0;
      do value(join(path, std::to_string(k++)), out);
      while (take(','));
      expect(']');
    } else if (c == '"') {
      out.emplace_back(path, string());
    } else if (word("true") || word("false") || word("null")) {
      out.emplace_back(path, last_word_ == "null" ? "" : last_word_);
    } else {
      const std::size_t from = i_;
      while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) ||
                                std::string("+-.eE").find(s_[i_]) != std::string::npos))
        ++i_;
      if (i_ == from) fail("expected a value");
      out.emplace_back(path, s_.substr(from, i_ - from));
    }
  }
  bool word(const char* w) {
    const std::string x(w);
    if (s_.compare(i_, x.size(), x) != 0) return false;
    i_ += x.size();
    last_word_ = x;
    return true;
  }
  std::string string() {
    if (i_ >= s_.size() || s_[i_] != '"') fail("expected a string");
    ++i_;
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) break;
      c = s_[i_++];
      switch (c) {
        case 'n':
          out += '\n';
          break;
        case 't':
          out += '\t';
          break;
        case 'r':
          out += '\r';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'u': {
          if (i_ + 4 > s_.size()) fail("short \\u escape");
          for (std::size_t k = i_; k < i_ + 4; ++k)
            if (!std::isxdigit(static_cast<unsigned char>(s_[k]))) fail("bad \\u escape");
          const unsigned code = static_cast<unsigned>(std::stoul(s_.substr(i_, 4), nullptr, 16));
          i_ += 4;
          // UTF-8 of a code point of the basic plane (the summaries escape only control characters).
          if (code < 0x80)
            out += static_cast<char>(code);
          else if (code < 0x800)
            out += static_cast<char>(0xC0 | (code >> 6)), out += static_cast<char>(0x80 | (code & 0x3F));
          else
            out += static_cast<char>(0xE0 | (code >> 12)), out += static_cast<char>(0x80 | ((code >> 6) & 0x3F)),
                out += static_cast<char>(0x80 | (code & 0x3F));
          break;
        }
        default:
          out += c;  // \" \\ \/
      }
    }
    if (i_ >= s_.size()) fail("unterminated string");
    ++i_;
    return out;
  }

  const std::string& s_;
  const std::string& source_;
  std::size_t i_ = 0;
  std::string last_word_;
};

}  // namespace

std::vector<std::pair<std::string, std::string>> flat_json(const std::string& text, const std::string& source) {
  std::vector<std::pair<std::string, std::string>> out;
  Reader(text, source).document(out);
  return out;
}

}  // namespace sheetflow
