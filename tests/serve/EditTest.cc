// tools/serve/Edit.h: the editor's changes to a diagram file change the
// value and nothing else, on every example and box of the project.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <pugixml.hpp>
#include <sstream>

#include "engine/diagram/Diagram.h"
#include "tools/serve/Edit.h"

namespace e2e {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The one place where `a` and `b` differ: [begin, a_end) of a against
// [begin, b_end) of b.
struct Difference {
  std::size_t begin, a_end, b_end;
};
Difference Differ(const std::string& a, const std::string& b) {
  std::size_t begin = 0;
  while (begin < a.size() && begin < b.size() && a[begin] == b[begin]) ++begin;
  std::size_t ea = a.size(), eb = b.size();
  while (ea > begin && eb > begin && a[ea - 1] == b[eb - 1]) --ea, --eb;
  return {begin, ea, eb};
}

const char* kDiagram = R"(<?xml version="1.0"?>
<!-- a comment that stays -->
<diagram name="d" rate="1024" duration="1">
  <param name="k" value="2"/>   <!-- N/m -->
  <block name="g" type="Gain"><param name="gain" value='k*"1"'/></block>
  <block name="s" type="Sine">
    <param name="amplitude"   value="1"/> <param name="frequency" value="3"/>
  </block>
  <block name="c" type="Constant" />
  <connect from="s.out" to="g.in"/>
</diagram>
)";

TEST(Edit, ChangesTheValueAndNothingElse) {
  const std::string edited = SetParamValue(kDiagram, "d.xml", {"", "s", "frequency"}, "4.5");
  std::string expected = kDiagram;
  expected.replace(expected.find("value=\"3\""), 9, "value=\"4.5\"");
  EXPECT_EQ(edited, expected);
  // The spacing of the other parameter on the line, and its quotes, stay.
  const std::string single = SetParamValue(kDiagram, "d.xml", {"", "g", "gain"}, "3*k");
  expected = kDiagram;
  expected.replace(expected.find("'k*\"1\"'"), 7, "'3*k'");
  EXPECT_EQ(single, expected);
  const std::string top = SetParamValue(kDiagram, "d.xml", {"", "", "k"}, "5");
  expected = kDiagram;
  expected.replace(expected.find("value=\"2\""), 9, "value=\"5\"");
  EXPECT_EQ(top, expected);
}

TEST(Edit, QuotesAndMarkupAreEscapedAndReadBack) {
  const std::string value = "a\"b'c<d>&e";
  for (const char* block : {"s", "g"}) {  // a double-quoted and a single-quoted attribute
    const std::string param = block[0] == 's' ? "amplitude" : "gain";
    const std::string edited = SetParamValue(kDiagram, "d.xml", {"", block, param}, value);
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_string(edited.c_str()));
    const auto node = doc.child("diagram").find_child_by_attribute("block", "name", block);
    EXPECT_EQ(
        value,
        node.find_child_by_attribute("param", "name", param.c_str()).attribute("value").value());
  }
}

TEST(Edit, AParameterLeftAtItsDefaultIsAddedOnTheBlocksLine) {
  // <block …/> opens to hold it; a block with children takes it first.
  const std::string c = SetParamValue(kDiagram, "d.xml", {"", "c", "value"}, "7");
  EXPECT_NE(c.find(R"(<block name="c" type="Constant" ><param name="value" value="7"/></block>)"),
            std::string::npos);
  const std::string s = SetParamValue(kDiagram, "d.xml", {"", "s", "phase"}, "90");
  EXPECT_NE(s.find(R"(<block name="s" type="Sine"><param name="phase" value="90"/>)"),
            std::string::npos);
  for (const std::string& text : {c, s}) {
    const Difference d = Differ(kDiagram, text);
    EXPECT_EQ(std::count(text.begin(), text.begin() + d.begin, '\n'),
              std::count(text.begin(), text.begin() + d.b_end, '\n'));  // on one line
    const Diagram loaded = LoadDiagramText(text, "d.xml");
    EXPECT_EQ(loaded.top.blocks.size(), 3u);
  }
  EXPECT_EQ(LoadDiagramText(c, "d.xml").top.blocks[2].params.at(0).value, "7");
}

TEST(Edit, WhatIsNotThereIsAnErrorAtItsLine) {
  try {
    SetParamValue(kDiagram, "d.xml", {"", "nothere", "x"}, "1");
    FAIL();
  } catch (const DiagramError& e) {
    EXPECT_EQ(std::string(e.what()), "d.xml:3: error: no block 'nothere' here");
  }
  EXPECT_THROW(SetParamValue(kDiagram, "d.xml", {"Box", "g", "gain"}, "1"), DiagramError);
  EXPECT_THROW(SetParamValue(kDiagram, "d.xml", {"", "", "nothere"}, "1"), DiagramError);
  EXPECT_THROW(SetParamValue(kDiagram, "d.xml", {"", "g", "gain"}, "1\n2"), DiagramError);
  EXPECT_THROW(SetParamValue("<diagram", "d.xml", {"", "g", "gain"}, "1"), DiagramError);
}

const char* kLibrary = R"(<library name="l">
  <box name="B">
    <input name="u"/>
    <output name="y"/>
    <block name="g" type="Gain"/>
    <connect from="u" to="g.in"/> <connect from="g.out" to="y"/>
  </box>
</library>
)";

TEST(Edit, AProbeIsAddedOnALineOfItsOwnAndRemovedWithIt) {
  const std::string probe = R"(<probe name="p" signal="g.out"/>)";
  const std::string added = SetParamValue(kDiagram, "d.xml", {"", "c", "value"}, "1");
  const std::string with = AddElement(added, "d.xml", "", probe);
  // After the last element (no probe yet), indented as it, its own line.
  std::string expected = added;
  const std::string last = R"(<connect from="s.out" to="g.in"/>)";
  expected.insert(expected.find(last) + last.size(), std::string("\n  ") + probe);
  EXPECT_EQ(with, expected);
  const Diagram d = LoadDiagramText(with, "d.xml");
  ASSERT_EQ(d.top.probes.size(), 1u);
  EXPECT_EQ(d.top.probes[0].signal, "g.out");
  EXPECT_EQ(d.top.probes[0].where.line, 11);
  // A second goes after the first; removing both gives the text back.
  const std::string two = AddElement(with, "d.xml", "", R"(<probe name="q" signal="s.out"/>)");
  EXPECT_NE(two.find(probe + R"(
  <probe name="q")"),
            std::string::npos);
  EXPECT_EQ(RemoveElement(RemoveElement(two, "d.xml", "", "probe", "name", "q"), "d.xml", "",
                          "probe", "name", "p"),
            added);
}

TEST(Edit, AConnectionSharingItsLineLeavesTheRestOfIt) {
  const std::string removed = RemoveElement(kLibrary, "l.xml", "B", "connect", "to", "y");
  std::string expected = kLibrary;
  expected.erase(expected.find(R"( <connect from="g.out" to="y"/>)"), 31);
  EXPECT_EQ(removed, expected);
  const std::string again = AddElement(removed, "l.xml", "B", R"(<connect from="g.out" to="y"/>)");
  EXPECT_NE(again.find(R"(to="g.in"/>
    <connect from="g.out" to="y"/>
  </box>)"),
            std::string::npos);
}

TEST(Edit, ABlockGoesWithItsConnectionsAndProbes) {
  // s feeds g; a probe reads s.out; c stands alone.
  const std::string probed =
      AddElement(kDiagram, "d.xml", "", R"(<probe name="p" signal="s.out"/>)");
  const std::string without = RemoveBlock(probed, "d.xml", "", "s");
  std::string expected = kDiagram;
  const std::size_t from = expected.find("  <block name=\"s\"");
  expected.erase(from, expected.find("</block>\n", from) + 9 - from);
  const std::string connect = "  <connect from=\"s.out\" to=\"g.in\"/>\n";
  expected.erase(expected.find(connect), connect.size());
  EXPECT_EQ(without, expected);
  EXPECT_EQ(LoadDiagramText(without, "d.xml").top.blocks.size(), 2u);
  // A block added, then removed: the text as it was.
  const std::string added = AddElement(kDiagram, "d.xml", "", R"(<block name="x" type="Gain"/>)");
  EXPECT_NE(added.find("<block name=\"c\" type=\"Constant\" />\n  <block name=\"x\""),
            std::string::npos);
  EXPECT_EQ(RemoveBlock(added, "d.xml", "", "x"), kDiagram);
  EXPECT_THROW(RemoveBlock(kDiagram, "d.xml", "", "none"), DiagramError);
}

TEST(Edit, WhatIsNotThereToRemoveOrAddToIsAnError) {
  EXPECT_THROW(RemoveElement(kDiagram, "d.xml", "", "probe", "name", "none"), DiagramError);
  EXPECT_THROW(RemoveElement(kLibrary, "l.xml", "C", "connect", "to", "y"), DiagramError);
  EXPECT_THROW(AddElement(kLibrary, "l.xml", "C", "<probe/>"), DiagramError);
  EXPECT_THROW(AddElement(kDiagram, "d.xml", "", "<probe"), DiagramError);
}

// Every parameter of every block and box of the project's examples and
// boxes: set to its own value, the file is the same to the byte; set to
// another, it differs in that value only and reads back with it.
TEST(Edit, EveryParameterOfTheProjectsFiles) {
  int params = 0;
  for (const char* folder : {"examples", "boxes", "examples/lib"}) {
    for (const auto& entry : fs::directory_iterator(fs::path(E2ESIM_SOURCE_DIR) / folder)) {
      if (entry.path().extension() != ".xml") continue;
      const std::string text = Read(entry.path());
      pugi::xml_document doc;
      ASSERT_TRUE(doc.load_string(text.c_str())) << entry.path();
      const pugi::xml_node root = doc.document_element();
      std::vector<std::pair<std::string, pugi::xml_node>> containers;
      if (std::string(root.name()) == "diagram") containers.push_back({"", root});
      for (pugi::xml_node box : root.children("box"))
        containers.push_back({box.attribute("name").value(), box});
      for (const auto& [box, container] : containers) {
        std::vector<std::pair<std::string, pugi::xml_node>> owners{{"", container}};
        for (pugi::xml_node b : container.children("block"))
          owners.push_back({b.attribute("name").value(), b});
        for (const auto& [block, owner] : owners)
          for (pugi::xml_node p : owner.children("param")) {
            const ParamTarget target{box, block, p.attribute("name").value()};
            const std::string value = p.attribute("value").value();
            const std::string where =
                entry.path().string() + " " + box + "/" + block + "/" + target.param;
            EXPECT_EQ(SetParamValue(text, entry.path().string(), target, value), text) << where;
            const std::string edited =
                SetParamValue(text, entry.path().string(), target, value + "+1");
            // Within the value's quotes (a value written over several
            // lines becomes one: XML reads its line breaks as spaces).
            const Difference d = Differ(text, edited);
            const std::string before = text.substr(d.begin, d.a_end - d.begin);
            EXPECT_EQ(before.find_first_of("<>\"'="), std::string::npos) << where;
            pugi::xml_document again;
            ASSERT_TRUE(again.load_string(edited.c_str())) << where;
            pugi::xml_node c = again.document_element();
            if (!box.empty()) c = c.find_child_by_attribute("box", "name", box.c_str());
            if (!block.empty()) c = c.find_child_by_attribute("block", "name", block.c_str());
            EXPECT_EQ(c.find_child_by_attribute("param", "name", target.param.c_str())
                          .attribute("value")
                          .value(),
                      value + "+1")
                << where;
            ++params;
          }
      }
    }
  }
  EXPECT_GT(params, 300);
}

}  // namespace
}  // namespace e2e
