// A small, strict XML reader (elements, attributes, text, comments, CDATA, the five entities and
// character references): enough for Xface's .fdp files without a new dependency.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fapmuscle {

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;  ///< character data directly inside this element, concatenated
  std::vector<std::unique_ptr<XmlElement>> children;
  int line = 0;  ///< line of the start tag

  /// The attribute's value, or nullptr.
  const std::string* attribute(std::string_view key) const;
  /// Direct children with this name.
  std::vector<const XmlElement*> children_named(std::string_view child) const;
};

/// Parses a whole document; returns its root element. Throws FapFormatError(file, line, reason)
/// for malformed XML (unclosed or mismatched tags, bad entities, nesting deeper than 200, ...).
std::unique_ptr<XmlElement> parse_xml(std::string_view text, const std::string& file);

}  // namespace fapmuscle
