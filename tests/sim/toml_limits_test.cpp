// The TOML reader's limits: a file that would overflow toml++'s recursion or exhaust
// memory is refused before it is parsed, with the file and line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "sim/scenario.hpp"
#include "sim/scenario_error.hpp"
#include "sim/toml_file.hpp"

namespace servopneu::sim {
namespace {

class TomlLimits : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    path_ = std::filesystem::temp_directory_path() /
            ("servopneu_toml_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".toml");
    std::ofstream(path_, std::ios::binary) << text;
    return path_.string();
  }
  void TearDown() override { std::filesystem::remove(path_); }

  // The message of the ScenarioError that loading throws ("" if none).
  std::string error_of(const std::string& text) {
    try {
      load_scenario(write(text));
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  }

  static std::string repeat(const std::string& s, std::size_t n) {
    std::string out;
    out.reserve(s.size() * n);
    for (std::size_t i = 0; i < n; ++i) out += s;
    return out;
  }

  std::filesystem::path path_;
};

// 60 KB of "a.a.a...": toml++ recursed once per level and overflowed the stack (SIGSEGV).
TEST_F(TomlLimits, ADeepDottedKeyIsRefusedWithFileAndLine) {
  const std::string e = error_of("# deep\n" + repeat("a.", 30000) + "a = 1\n");
  EXPECT_NE(e.find(path_.string() + ":2: "), std::string::npos) << e;
  EXPECT_NE(e.find("nesting deeper than"), std::string::npos) << e;
}

TEST_F(TomlLimits, DeepArraysAndInlineTablesAndHeadersAreRefused) {
  EXPECT_NE(error_of("x = " + repeat("[", 30000) + repeat("]", 30000) + "\n").find("nesting"),
            std::string::npos);
  EXPECT_NE(
      error_of("x = " + repeat("{a=", 30000) + "1" + repeat("}", 30000) + "\n").find("nesting"),
      std::string::npos);
  EXPECT_NE(error_of("[" + repeat("t.", 30000) + "t]\n").find("nesting"), std::string::npos);
}

TEST_F(TomlLimits, AHugeArrayIsRefusedBeforeItIsParsed) {
  const std::string e = error_of("\n\nx = [" + repeat("1,", kTomlMaxArrayElements + 10) + "1]\n");
  EXPECT_NE(e.find(path_.string() + ":3: "), std::string::npos) << e;
  EXPECT_NE(e.find("array of more than"), std::string::npos) << e;
}

// 50 MB of array took 1.5 GB and aborted on bad_alloc.
TEST_F(TomlLimits, ABigFileIsRefusedByItsSize) {
  const std::string e = error_of("x = [" + repeat("1,", 2 * kTomlMaxFileBytes) + "1]\n");
  EXPECT_NE(e.find(path_.string() + ": "), std::string::npos) << e;
  EXPECT_NE(e.find("bytes, more than the"), std::string::npos) << e;
}

// Dots, brackets and commas inside strings and comments are text, not structure, and a
// few levels of real nesting are fine.
TEST_F(TomlLimits, StringsAndCommentsDoNotCount) {
  const std::string text = "# " + repeat("[{a.", 100) + "\n" +
                           "[run]\n"
                           "duration_s = 0.5 # " +
                           repeat("a.", 100) +
                           "\n"
                           "[axis]\n"
                           "payload_kg = 1.5\n";
  const auto grid =
      write(text + "note = \"" + repeat("a.[", 100) + "\"\n" + "more = '''\n" + repeat("b.{", 100) +
            "\n'''\n" + "list = [" + repeat("\"x\",", 1000) + "\"y\"]\n");
  const toml::table t = parse_toml_file(grid, "scenario");
  EXPECT_EQ(t["axis"]["payload_kg"].value_or(0.0), 1.5);
  EXPECT_EQ(t["axis"]["list"].as_array()->size(), 1001u);
}

}  // namespace
}  // namespace servopneu::sim
