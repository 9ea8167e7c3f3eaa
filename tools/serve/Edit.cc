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

void Load(pugi::xml_document& doc, const std::string& text, const std::string& file) {
  if (!doc.load_buffer(text.data(), text.size()))
    throw DiagramError({file, 0}, "malformed XML: the file is not edited");
}

pugi::xml_node Container(const pugi::xml_document& doc, const std::string& file,
                         const std::string& box) {
  pugi::xml_node container = doc.document_element();
  if (!box.empty()) {
    container = Named(container, "box", box);
    if (!container) throw DiagramError({file, 0}, "no box '" + box + "' in this file");
  }
  return container;
}

// Past the end of the markup that starts with `open` at text[i] and ends
// with `close` (a comment, a CDATA section, a processing instruction);
// npos when it does not end.
std::size_t Past(const std::string& text, std::size_t i, std::string_view open,
                 std::string_view close) {
  const std::size_t at = text.find(close, i + open.size());
  return at == std::string::npos ? at : at + close.size();
}

// The end of element `n` in the text: past its "/>" or its end tag. The
// content is scanned as XML — comments, CDATA sections and processing
// instructions skipped whole, nested elements counted — so that nothing
// inside them (a comment holding "</probe>", say) is taken for the end.
std::size_t TagEnd(const std::string& text, const pugi::xml_node& n) {
  const std::size_t lt = TagStart(text, n);
  const StartTag tag = ScanStartTag(text, lt, "");
  if (tag.close == std::string::npos) return std::string::npos;
  if (tag.empty) return tag.close + 1;
  int depth = 1;
  for (std::size_t i = text.find('<', tag.close); i != std::string::npos; i = text.find('<', i)) {
    const std::string_view rest(text.data() + i, text.size() - i);
    if (rest.substr(0, 4) == "<!--") {
      i = Past(text, i, "<!--", "-->");
    } else if (rest.substr(0, 9) == "<![CDATA[") {
      i = Past(text, i, "<![CDATA[", "]]>");
    } else if (rest.substr(0, 2) == "<?") {
      i = Past(text, i, "<?", "?>");
    } else if (rest.substr(0, 2) == "</") {
      const std::size_t gt = text.find('>', i);
      if (gt == std::string::npos) return gt;
      if (--depth == 0) return gt + 1;
      i = gt + 1;
    } else {
      const StartTag inner = ScanStartTag(text, i, "");
      if (inner.close == std::string::npos) return std::string::npos;
      if (!inner.empty) ++depth;
      i = inner.close + 1;
    }
    if (i == std::string::npos) return i;
  }
  return std::string::npos;
}

}  // namespace

std::string XmlAttribute(const std::string& value) { return Escape(value, '"'); }

std::string AddElement(const std::string& text, const std::string& file, const std::string& box,
                       const std::string& element) {
  pugi::xml_document doc;
  Load(doc, text, file);
  const pugi::xml_node container = Container(doc, file, box);
  pugi::xml_document piece;
  if (!piece.load_string(element.c_str()) || !piece.document_element())
    throw DiagramError({file, 0}, "not an element: " + element);
  const std::string tag = piece.document_element().name();
  pugi::xml_node after;
  for (pugi::xml_node n : container.children())
    if (n.type() == pugi::node_element && (tag == n.name() || !after || after.name() != tag))
      after = n;
  std::size_t at;
  std::string indent = "  ";
  if (after) {
    at = TagEnd(text, after);
    const std::size_t lt = TagStart(text, after);
    const std::size_t line = text.rfind('\n', lt);
    const std::size_t begin = line == std::string::npos ? 0 : line + 1;
    indent = text.substr(begin, lt - begin);
    if (indent.find_first_not_of(" \t") != std::string::npos) indent = "  ";
    // After the rest of that line (a comment beside it, say).
    const std::size_t eol = text.find('\n', at);
    at = eol == std::string::npos ? text.size() : eol;
  } else {
    const std::size_t lt = TagStart(text, container);
    const StartTag open = ScanStartTag(text, lt, "");
    if (open.close == std::string::npos) throw DiagramError({file, 0}, "malformed container");
    if (open.empty)
      throw DiagramError({file, LineAt(text, lt)},
                         "an empty <" + std::string(container.name()) + "/> cannot take elements");
    at = open.close + 1;
    const std::size_t line = text.rfind('\n', lt);
    const std::size_t begin = line == std::string::npos ? 0 : line + 1;
    indent = text.substr(begin, lt - begin) + "  ";
    if (indent.find_first_not_of(" \t") != std::string::npos) indent = "  ";
  }
  return text.substr(0, at) + "\n" + indent + element + text.substr(at);
}

std::string RemoveElement(const std::string& text, const std::string& file, const std::string& box,
                          const std::string& tag, const std::string& attribute,
                          const std::string& value) {
  pugi::xml_document doc;
  Load(doc, text, file);
  const pugi::xml_node container = Container(doc, file, box);
  pugi::xml_node found;
  for (pugi::xml_node n : container.children(tag.c_str()))
    if (value == n.attribute(attribute.c_str()).value()) found = n;
  if (!found)
    throw DiagramError({file, LineAt(text, TagStart(text, container))},
                       "no <" + tag + "> with " + attribute + "=\"" + value + "\" here");
  std::size_t begin = TagStart(text, found);
  std::size_t end = TagEnd(text, found);
  if (end == std::string::npos)
    throw DiagramError({file, LineAt(text, begin)}, "malformed <" + tag + ">");
  // The whole line when nothing else is on it.
  const std::size_t line = text.rfind('\n', begin == 0 ? 0 : begin - 1);
  const std::size_t line_begin = line == std::string::npos || begin == 0 ? 0 : line + 1;
  std::size_t line_end = text.find('\n', end);
  if (line_end == std::string::npos) line_end = text.size();
  const auto blank = [&](std::size_t a, std::size_t b) {
    return text.substr(a, b - a).find_first_not_of(" \t\r") == std::string::npos;
  };
  const bool first = blank(line_begin, begin), last = blank(end, line_end);
  if (first && last && line_begin > 0) {
    begin = line_begin - 1;  // with the line break before it
    end = line_end;
  } else if (last) {  // and the spaces that separated it from the one before
    while (begin > line_begin && (text[begin - 1] == ' ' || text[begin - 1] == '\t')) --begin;
  } else if (first) {  // and the spaces before the next
    while (end < line_end && (text[end] == ' ' || text[end] == '\t')) ++end;
  }
  return text.substr(0, begin) + text.substr(end);
}

std::string RemoveBlock(const std::string& text, const std::string& file, const std::string& box,
                        const std::string& name) {
  std::string out = RemoveElement(text, file, box, "block", "name", name);
  const std::string port = name + ".";
  const auto of_block = [&](const char* signal) { return std::string(signal).rfind(port, 0) == 0; };
  // What names it goes with it, one element at a time (each removal
  // moves the offsets of the rest).
  for (bool again = true; again;) {
    again = false;
    pugi::xml_document doc;
    Load(doc, out, file);
    const pugi::xml_node container = Container(doc, file, box);
    for (pugi::xml_node c : container.children("connect"))
      if (of_block(c.attribute("from").value()) || of_block(c.attribute("to").value())) {
        out = RemoveElement(out, file, box, "connect", "to", c.attribute("to").value());
        again = true;
        break;
      }
    if (again) continue;
    for (pugi::xml_node p : container.children("probe"))
      if (of_block(p.attribute("signal").value())) {
        out = RemoveElement(out, file, box, "probe", "name", p.attribute("name").value());
        again = true;
        break;
      }
  }
  return out;
}

std::string SetParamValue(const std::string& text, const std::string& file,
                          const ParamTarget& target, const std::string& value) {
  for (unsigned char c : value)
    if (c < 0x20 || c == 0x7f)
      throw DiagramError({file, 0},
                         "parameter " + target.param +
                             ": a value cannot hold a control character or a line break");
  pugi::xml_document doc;
  Load(doc, text, file);
  const pugi::xml_node container = Container(doc, file, target.box);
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
