#include "sim/toml_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "sim/scenario_error.hpp"

namespace servopneu::sim {

namespace {

// A lexical pass over the text that skips strings and comments and measures what toml++
// would recurse into: open brackets and braces, plus the dots of a dotted key (each part
// is one more table level). Throws a ScenarioError naming the line of the first excess.
class NestingCheck {
 public:
  NestingCheck(const std::string& path, const std::string& text) : path_(path), text_(text) {}

  void run() {
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '\n') {
        ++line_;
        end_token();
        ++i_;
      } else if (c == '#') {
        while (i_ < text_.size() && text_[i_] != '\n') ++i_;
      } else if (c == '"' || c == '\'') {
        skip_string(c);
      } else if (c == '[' || c == '{') {
        end_token();
        open_.push_back({c, 0});
        check_depth();
        ++i_;
      } else if (c == ']' || c == '}') {
        end_token();
        if (!open_.empty()) open_.pop_back();
        ++i_;
      } else if (c == ',' || c == '=') {
        end_token();
        count_element(c);
        ++i_;
      } else if (c == '.') {
        ++dots_;
        check_depth();
        ++i_;
      } else {
        ++i_;
      }
    }
  }

 private:
  struct Open {
    char bracket;
    std::size_t elements;  // commas seen, at this level
  };

  // A float has one dot; a dotted key "a.b.c" has one per extra table level.
  void end_token() { dots_ = 0; }

  void count_element(char c) {
    if (c != ',' || open_.empty() || open_.back().bracket != '[') return;
    if (++open_.back().elements >= kTomlMaxArrayElements)
      fail("an array of more than " + std::to_string(kTomlMaxArrayElements) + " elements");
  }

  void check_depth() {
    if (static_cast<int>(open_.size()) + dots_ > kTomlMaxDepth)
      fail("nesting deeper than " + std::to_string(kTomlMaxDepth) +
           " levels (tables, arrays and dotted keys together)");
  }

  void skip_string(char quote) {
    const bool multiline = text_.compare(i_, 3, std::string(3, quote)) == 0;
    i_ += multiline ? 3 : 1;
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '\\' && quote == '"') {
        if (i_ + 1 < text_.size() && text_[i_ + 1] == '\n') ++line_;
        i_ += 2;
        continue;
      }
      if (c == '\n') {
        if (!multiline) return;  // toml++ reports the unterminated string
        ++line_;
      }
      if (c == quote && (!multiline || text_.compare(i_, 3, std::string(3, quote)) == 0)) {
        i_ += multiline ? 3 : 1;
        return;
      }
      ++i_;
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw ScenarioError(path_ + ":" + std::to_string(line_) + ": refused before parsing: " + what);
  }

  const std::string& path_;
  const std::string& text_;
  std::size_t i_ = 0;
  std::size_t line_ = 1;
  int dots_ = 0;
  std::vector<Open> open_;
};

}  // namespace

toml::table parse_toml_file(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ScenarioError(path + ": cannot read the " + what + " file (no such file)");
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) throw ScenarioError(path + ": cannot read the " + what + " file: " + ec.message());
  if (bytes > kTomlMaxFileBytes)
    throw ScenarioError(path + ": " + std::to_string(bytes) + " bytes, more than the " +
                        std::to_string(kTomlMaxFileBytes) + " a " + what + " file may have");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (!in) throw ScenarioError(path + ": cannot read the " + what + " file");
  return parse_toml_text(buffer.str(), path, what);
}

toml::table parse_toml_text(const std::string& text, const std::string& source, const char* what) {
  if (text.size() > kTomlMaxFileBytes)  // a file that grew between the size check and the read
    throw ScenarioError(source + ": more than " + std::to_string(kTomlMaxFileBytes) + " bytes, " +
                        "more than a " + what + " file may have");
  NestingCheck(source, text).run();
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(source + ":" + std::to_string(e.source().begin.line) + ":" +
                        std::to_string(e.source().begin.column) +
                        ": TOML syntax error: " + std::string(e.description()));
  }
}

}  // namespace servopneu::sim
