#include "fap/xml_reader.h"

#include <cctype>
#include <cstring>

#include "fap/fap_error.h"

namespace fapmuscle {
namespace {

constexpr int kMaxDepth = 200;  // far beyond any .fdp; keeps hostile input off the stack limit

bool is_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
         c == ':' || static_cast<unsigned char>(c) >= 0x80;
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& file)
      : p_(text.data()), end_(text.data() + text.size()), file_(file) {}

  std::unique_ptr<XmlElement> document() {
    if (end_ - p_ >= 3 && std::memcmp(p_, "\xEF\xBB\xBF", 3) == 0) p_ += 3;  // UTF-8 BOM
    skip_misc();
    if (p_ >= end_ || *p_ != '<') fail("expected the root element");
    auto root = element(0);
    skip_misc();
    if (p_ < end_) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& reason) const {
    throw FapFormatError(file_, line_, reason);
  }

  void advance(size_t n) {
    for (size_t i = 0; i < n && p_ < end_; ++i, ++p_)
      if (*p_ == '\n') ++line_;
  }
  bool starts(const char* s) const {
    size_t n = std::strlen(s);
    return static_cast<size_t>(end_ - p_) >= n && std::memcmp(p_, s, n) == 0;
  }
  void skip_until(const char* close, const char* what) {
    const char* hit = nullptr;
    size_t n = std::strlen(close);
    for (const char* q = p_; q + n <= end_; ++q)
      if (std::memcmp(q, close, n) == 0) {
        hit = q;
        break;
      }
    if (!hit) fail(std::string("unterminated ") + what);
    advance(hit + n - p_);
  }
  void skip_space() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\n')) advance(1);
  }
  // Whitespace, comments, processing instructions and a DOCTYPE outside the root.
  void skip_misc() {
    for (;;) {
      skip_space();
      if (starts("<?")) {
        skip_until("?>", "processing instruction");
      } else if (starts("<!--")) {
        skip_until("-->", "comment");
      } else if (starts("<!DOCTYPE")) {
        skip_until(">", "DOCTYPE");
      } else {
        return;
      }
    }
  }
  std::string name() {
    const char* b = p_;
    while (p_ < end_ && is_name_char(*p_)) ++p_;
    if (p_ == b) fail("expected a name");
    return std::string(b, p_);
  }
  // Decodes character data up to `stop` (exclusive), resolving entities.
  void decode_into(std::string& out, const char* b, const char* e) {
    for (const char* q = b; q < e; ++q) {
      if (*q != '&') {
        out += *q;
        continue;
      }
      const char* semi = static_cast<const char*>(std::memchr(q, ';', e - q));
      if (!semi || semi - q > 10) fail("unterminated entity reference");
      std::string_view ent(q + 1, semi - q - 1);
      if (ent == "lt")
        out += '<';
      else if (ent == "gt")
        out += '>';
      else if (ent == "amp")
        out += '&';
      else if (ent == "quot")
        out += '"';
      else if (ent == "apos")
        out += '\'';
      else if (ent.size() > 1 && ent[0] == '#') {
        bool hex = ent[1] == 'x' || ent[1] == 'X';
        unsigned long cp = 0;
        size_t start = hex ? 2 : 1;
        if (start >= ent.size()) fail("empty character reference");
        for (size_t i = start; i < ent.size(); ++i) {
          char c = ent[i];
          int d = std::isdigit(static_cast<unsigned char>(c)) ? c - '0'
                  : hex && std::isxdigit(static_cast<unsigned char>(c))
                      ? std::tolower(static_cast<unsigned char>(c)) - 'a' + 10
                      : -1;
          if (d < 0) fail("bad character reference &" + std::string(ent) + ";");
          cp = cp * (hex ? 16 : 10) + d;
          if (cp > 0x10FFFF) fail("character reference out of range");
        }
        append_utf8(out, cp);
      } else {
        fail("unknown entity &" + std::string(ent) + ";");
      }
      q = semi;
    }
  }
  static void append_utf8(std::string& out, unsigned long cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  std::unique_ptr<XmlElement> element(int depth) {
    if (depth > kMaxDepth) fail("elements nested deeper than " + std::to_string(kMaxDepth));
    auto el = std::make_unique<XmlElement>();
    el->line = line_;
    advance(1);  // '<'
    el->name = name();
    for (;;) {
      skip_space();
      if (p_ >= end_) fail("unterminated start tag <" + el->name + ">");
      if (*p_ == '/') {
        if (!starts("/>")) fail("expected '/>' in <" + el->name + ">");
        advance(2);
        return el;
      }
      if (*p_ == '>') {
        advance(1);
        break;
      }
      std::string key = name();
      skip_space();
      if (p_ >= end_ || *p_ != '=') fail("attribute " + key + " has no value");
      advance(1);
      skip_space();
      if (p_ >= end_ || (*p_ != '"' && *p_ != '\''))
        fail("attribute " + key + ": expected a quote");
      char q = *p_;
      advance(1);
      const char* b = p_;
      while (p_ < end_ && *p_ != q) {
        if (*p_ == '<') fail("'<' inside attribute " + key);
        advance(1);
      }
      if (p_ >= end_) fail("unterminated attribute " + key);
      std::string value;
      decode_into(value, b, p_);
      advance(1);
      for (const auto& [k, v] : el->attributes)
        if (k == key) fail("duplicate attribute " + key + " in <" + el->name + ">");
      el->attributes.emplace_back(std::move(key), std::move(value));
    }
    // Content: text, children, comments, CDATA, until the matching end tag.
    for (;;) {
      const char* b = p_;
      while (p_ < end_ && *p_ != '<') advance(1);
      decode_into(el->text, b, p_);
      if (p_ >= end_)
        fail("element <" + el->name + "> (line " + std::to_string(el->line) + ") is not closed");
      if (starts("</")) {
        advance(2);
        std::string close = name();
        if (close != el->name)
          fail("</" + close + "> closes <" + el->name + "> (line " + std::to_string(el->line) +
               ")");
        skip_space();
        if (p_ >= end_ || *p_ != '>') fail("expected '>' after </" + close);
        advance(1);
        return el;
      }
      if (starts("<!--")) {
        skip_until("-->", "comment");
      } else if (starts("<![CDATA[")) {
        advance(9);
        const char* cb = p_;
        skip_until("]]>", "CDATA section");
        el->text.append(cb, p_ - 3);
      } else if (starts("<?")) {
        skip_until("?>", "processing instruction");
      } else {
        el->children.push_back(element(depth + 1));
      }
    }
  }

  const char* p_;
  const char* end_;
  const std::string& file_;
  int line_ = 1;
};

}  // namespace

const std::string* XmlElement::attribute(std::string_view key) const {
  for (const auto& [k, v] : attributes)
    if (k == key) return &v;
  return nullptr;
}

std::vector<const XmlElement*> XmlElement::children_named(std::string_view child) const {
  std::vector<const XmlElement*> out;
  for (const auto& c : children)
    if (c->name == child) out.push_back(c.get());
  return out;
}

std::unique_ptr<XmlElement> parse_xml(std::string_view text, const std::string& file) {
  return Parser(text, file).document();
}

}  // namespace fapmuscle
