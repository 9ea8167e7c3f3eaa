// Edits of a diagram file's text that keep everything else as written:
// comments, order, spacing and quoting. The editor of e2esim serve changes a
// file only through these.
#pragma once

#include <string>

namespace e2e {

// A parameter as the file writes it: a <param> of the <diagram> (box
// empty) or of a <box name="…">; of that container itself (block empty) or
// of one of its <block>s.
struct ParamTarget {
  std::string box;
  std::string block;
  std::string param;
};

// `text` (the file `file`) with the parameter's value attribute set to
// `value`, and nothing else changed. A block parameter that the file does
// not give yet is added as the block's first <param>, on its line. Throws
// DiagramError at the file (and line, where there is one) when the target is
// not in the text, or the value holds a control character.
std::string SetParamValue(const std::string& text, const std::string& file,
                          const ParamTarget& target, const std::string& value);

// `text` with `element` (the XML of one element, e.g. <probe name="a"
// signal="b.out"/>) added to the container `box` (empty: the <diagram>) on a
// line of its own: after the container's last element of the same tag, or
// else after its last element, indented as that one is. Throws DiagramError
// when the container is not in the text.
std::string AddElement(const std::string& text, const std::string& file, const std::string& box,
                       const std::string& element);

// `text` without the <tag> of container `box` whose attribute `attribute`
// is `value`; the line it stood on goes too when it held nothing else.
// Throws DiagramError when there is no such element.
std::string RemoveElement(const std::string& text, const std::string& file, const std::string& box,
                          const std::string& tag, const std::string& attribute,
                          const std::string& value);

// `text` without the <block name="…"> of container `box`, and without
// the connections to and from its ports and the probes of its signals.
std::string RemoveBlock(const std::string& text, const std::string& file, const std::string& box,
                        const std::string& name);

// An attribute value written for XML between double quotes.
std::string XmlAttribute(const std::string& value);

}  // namespace e2e
