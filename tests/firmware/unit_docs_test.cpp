// docs/plc.md lists every parameter row at its address; the page is generated from the
// table, and this keeps the two from drifting apart.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "firmware/unit/plc/register_map.hpp"
#include "firmware/unit/parameters/unit_parameters.hpp"

namespace {

using namespace servopneu::fw::unit;

std::string read_docs() {
  std::string here = __FILE__;  // .../tests/firmware/unit_docs_test.cpp
  const std::string root = here.substr(0, here.rfind("tests/firmware/"));
  std::ifstream in(root + "docs/plc.md");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(UnitDocs, EveryParameterRowIsDocumentedAtItsAddress) {
  const std::string docs = read_docs();
  ASSERT_FALSE(docs.empty()) << "docs/plc.md not found from " << __FILE__;
  for (std::size_t k = 0; k < kParameterCount<float>; ++k) {
    const std::string row = "| " + std::to_string(regs::kHoldingParamBase + 2 * k) + " | " +
                            std::to_string(k) + " | `" + kParameterTable<float>[k].name + "` |";
    EXPECT_NE(docs.find(row), std::string::npos) << row;
  }
}

}  // namespace
