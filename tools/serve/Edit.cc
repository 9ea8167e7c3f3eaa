#include "tools/serve/Edit.h"

#include <algorithm>
#include <pugixml.hpp>
#include <string_view>

#include "engine/core/Error.h"

namespace e2e {

namespace {

int LineAt(const std::string& text, std::size_t offset) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
}

// An attribute's value as it stands in the text: [begin, end) between the
// quotes, and the quote character.
struct ValueSpan {
  std::size_t begin = 0, end = 0;
  char quote = '"';
};

// The start tag beginning at text[lt] == '<': where it ends (the offset of
// its '>'), whether it closes itself, and the span of attribute `name`.
struct StartTag {
  std::size_t close = std::string::npos;
  bool empty = false;
  bool has = false;
  ValueSpan span;
};

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

StartTag ScanStartTag(const std::string& text, std::size_t lt, std::string_view name) {
  StartTag tag;
  std::size_t i = lt + 1;
  while (i < text.size() && !IsSpace(text[i]) && text[i] != '>' && text[i] != '/') ++i;
  while (i < text.size()) {
    while (i < text.size() && IsSpace(text[i])) ++i;
    if (i >= text.size()) break;
    if (text[i] == '>') {
      tag.close = i;
      return tag;
    }
    if (text[i] == '/' && i + 1 < text.size() && text[i + 1] == '>') {
      tag.close = i + 1;
      tag.empty = true;
      return tag;
    }
    const std::size_t name_begin = i;
    while (i < text.size() && !IsSpace(text[i]) && text[i] != '=') ++i;
    const std::string_view attr(text.data() + name_begin, i - name_begin);
    while (i < text.size() && IsSpace(text[i])) ++i;
    if (i >= text.size() || text[i] != '=') break;
    ++i;
    while (i < text.size() && IsSpace(text[i])) ++i;
    if (i >= text.size() || (text[i] != '"' && text[i] != '\'')) break;
    const char quote = text[i];
    const std::size_t value_begin = ++i;
    while (i < text.size() && text[i] != quote) ++i;
    if (i >= text.size()) break;
    if (attr == name) {
      tag.has = true;
      tag.span = {value_begin, i, quote};
    }
    ++i;
  }
  tag.close = std::string::npos;
  return tag;
}

std::string Escape(const std::string& value, char quote) {
  std::string out;
  for (char c : value) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == quote)
      out += quote == '"' ? "&quot;" : "&apos;";
    else
      out += c;
  }
  return out;
}

pugi::xml_node Named(const pugi::xml_node& parent, const char* element, const std::string& name) {
  for (pugi::xml_node n : parent.children(element))
    if (name == n.attribute("name").value()) return n;
  return {};
}

// The offset of the '<' that starts element `n` (pugixml gives the offset
// of its name).
std::size_t TagStart(const std::string& text, const pugi::xml_node& n) {
  std::size_t at = static_cast<std::size_t>(n.offset_debug());
  while (at > 0 && text[at] != '<') --at;
  return at;
}

}  // namespace

std::string SetParamValue(const std::string& text, const std::string& file,
                          const ParamTarget& target, const std::string& value) {
  for (unsigned char c : value)
    if (c < 0x20 || c == 0x7f)
      throw DiagramError({file, 0},
                         "parameter " + target.param +
                             ": a value cannot hold a control character or a line break");
  pugi::xml_document doc;
  if (!doc.load_buffer(text.data(), text.size()))
    throw DiagramError({file, 0}, "malformed XML: the file is not edited");
  pugi::xml_node container = doc.document_element();
  if (!target.box.empty()) {
    container = Named(container, "box", target.box);
    if (!container) throw DiagramError({file, 0}, "no box '" + target.box + "' in this file");
  }
  pugi::xml_node owner = container;
  if (!target.block.empty()) {
    owner = Named(container, "block", target.block);
    if (!owner)
      throw DiagramError({file, LineAt(text, TagStart(text, container))},
                         "no block '" + target.block + "' here");
  }
  if (pugi::xml_node param = Named(owner, "param", target.param)) {
    if (value == param.attribute("value").value()) return text;  // as XML reads it already
    const std::size_t lt = TagStart(text, param);
    const StartTag tag = ScanStartTag(text, lt, "value");
    if (tag.close == std::string::npos || !tag.has)
      throw DiagramError({file, LineAt(text, lt)},
                         "parameter " + target.param + " has no value attribute to edit");
    return text.substr(0, tag.span.begin) + Escape(value, tag.span.quote) +
           text.substr(tag.span.end);
  }
  if (target.block.empty())
    throw DiagramError({file, LineAt(text, TagStart(text, owner))},
                       "no parameter '" + target.param + "' here");
  // A parameter the block leaves at its default: given as its first child,
  // on the line of the block's start tag.
  const std::size_t lt = TagStart(text, owner);
  const StartTag tag = ScanStartTag(text, lt, "");
  if (tag.close == std::string::npos)
    throw DiagramError({file, LineAt(text, lt)}, "block '" + target.block + "': malformed tag");
  const std::string param =
      "<param name=\"" + Escape(target.param, '"') + "\" value=\"" + Escape(value, '"') + "\"/>";
  if (tag.empty)  // <block …/> becomes <block …><param …/></block>
    return text.substr(0, tag.close - 1) + ">" + param + "</block>" + text.substr(tag.close + 1);
  return text.substr(0, tag.close + 1) + param + text.substr(tag.close + 1);
}

}  // namespace e2e
