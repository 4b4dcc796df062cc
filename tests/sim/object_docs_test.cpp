// docs/plc.md holds every section of `servopneu objects --markdown` between its markers; this
// keeps the page from drifting from the dictionary.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "sim/object_docs.hpp"

namespace {

std::string read_plc_docs() {
  std::string here = __FILE__;  // .../tests/sim/object_docs_test.cpp
  const std::string root = here.substr(0, here.rfind("tests/sim/"));
  std::ifstream in(root + "docs/plc.md");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ObjectDocs, EverySectionIsInDocsPlcMdAsGenerated) {
  const std::string docs = read_plc_docs();
  ASSERT_FALSE(docs.empty()) << "docs/plc.md not found from " << __FILE__;
  for (const auto& section : servopneu::sim::object_sections()) {
    const std::string begin = servopneu::sim::begin_marker(section);
    const std::string end = servopneu::sim::end_marker(section);
    const auto from = docs.find(begin);
    ASSERT_NE(from, std::string::npos) << "docs/plc.md lacks the marker " << begin;
    const auto to = docs.find(end, from);
    ASSERT_NE(to, std::string::npos) << "docs/plc.md lacks the marker " << end;
    // A merge can leave a marker twice; the page would then show a stale copy.
    EXPECT_EQ(docs.find(begin, from + 1), std::string::npos)
        << "docs/plc.md holds the marker " << begin << " more than once";
    EXPECT_EQ(docs.find(end, to + 1), std::string::npos)
        << "docs/plc.md holds the marker " << end << " more than once";
    const std::string in_docs = docs.substr(from, to + end.size() + 1 - from);
    EXPECT_EQ(in_docs, servopneu::sim::marked_markdown(section))
        << "docs/plc.md's section '" << section.id
        << "' differs from the dictionary: replace it (markers included) by the output of "
           "`servopneu objects "
        << section.id << " --markdown` (scripts/update_plc_docs.py does every section)";
  }
}

TEST(ObjectDocs, SectionIdsAreUnique) {
  const auto& sections = servopneu::sim::object_sections();
  for (std::size_t i = 0; i < sections.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) EXPECT_STRNE(sections[i].id, sections[j].id);
}

}  // namespace
