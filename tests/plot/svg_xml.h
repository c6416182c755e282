// A small XML parser for the tests of clients/plot: enough for the SVG we
// write (declaration, comments, elements, attributes, text, the five named
// entities and numeric references). It rejects what is not well-formed —
// mismatched or unclosed tags, duplicate attributes, a bare '&' or '<' — so a
// parsed document is well-formed for these constructs.
#ifndef CDR_TESTS_PLOT_SVG_XML_H_
#define CDR_TESTS_PLOT_SVG_XML_H_

#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace cdr::testing {

struct XmlElement {
  std::string tag;
  std::map<std::string, std::string> attributes;  // entity-decoded values
  std::vector<std::unique_ptr<XmlElement>> children;
  std::string text;  // decoded character data directly inside this element

  std::string Attr(const std::string& name) const {
    const auto it = attributes.find(name);
    return it == attributes.end() ? std::string() : it->second;
  }
  double Number(const std::string& name) const { return std::stod(Attr(name)); }
  bool HasClass(const std::string& c) const {
    std::istringstream words(Attr("class"));
    std::string w;
    while (words >> w)
      if (w == c) return true;
    return false;
  }
  // Every element of the subtree (this one included) in document order.
  void Visit(const std::function<void(const XmlElement&)>& f) const {
    f(*this);
    for (const auto& c : children) c->Visit(f);
  }
  // Elements of the subtree with this tag (any if empty) and class (any if empty).
  std::vector<const XmlElement*> FindAll(const std::string& tag, const std::string& cls = "") const {
    std::vector<const XmlElement*> out;
    Visit([&](const XmlElement& e) {
      if ((tag.empty() || e.tag == tag) && (cls.empty() || e.HasClass(cls))) out.push_back(&e);
    });
    return out;
  }
  int Count(const std::string& tag, const std::string& cls = "") const {
    return static_cast<int>(FindAll(tag, cls).size());
  }
};

namespace xml_internal {

class Parser {
 public:
  explicit Parser(const std::string& s) : s_(s) {}

  absl::StatusOr<std::unique_ptr<XmlElement>> Document() {
    SkipMisc();
    if (Peek("<?xml")) {
      const auto end = s_.find("?>", i_);
      if (end == std::string::npos) return Error("unterminated XML declaration");
      i_ = end + 2;
    }
    SkipMisc();
    auto root = Element();
    if (!root.ok()) return root;
    SkipMisc();
    if (i_ != s_.size()) return Error("content after the root element");
    return root;
  }

 private:
  absl::Status Error(const std::string& what) const {
    return absl::InvalidArgumentError("XML at offset " + std::to_string(i_) + ": " + what);
  }
  bool Peek(const char* p) const { return s_.compare(i_, std::char_traits<char>::length(p), p) == 0; }
  void SkipSpace() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void SkipMisc() {
    for (;;) {
      SkipSpace();
      if (!Peek("<!--")) return;
      const auto end = s_.find("-->", i_);
      i_ = end == std::string::npos ? s_.size() : end + 3;
    }
  }
  static bool NameChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':' ||
           c == '.';
  }
  std::string Name() {
    const std::size_t start = i_;
    while (i_ < s_.size() && NameChar(s_[i_])) ++i_;
    return s_.substr(start, i_ - start);
  }
  // Decodes entities in s_[start, end).
  absl::StatusOr<std::string> Decode(std::size_t start, std::size_t end) const {
    std::string out;
    for (std::size_t k = start; k < end; ++k) {
      const char c = s_[k];
      if (c == '<') return absl::InvalidArgumentError("bare '<' in text or attribute");
      if (c != '&') {
        out += c;
        continue;
      }
      const auto semi = s_.find(';', k);
      if (semi == std::string::npos || semi >= end)
        return absl::InvalidArgumentError("bare '&' in text or attribute");
      const std::string ent = s_.substr(k + 1, semi - k - 1);
      static const std::map<std::string, char> named = {
          {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
      if (const auto it = named.find(ent); it != named.end()) {
        out += it->second;
      } else if (ent.size() > 1 && ent[0] == '#') {
        const long code = ent[1] == 'x' ? std::stol(ent.substr(2), nullptr, 16)
                                        : std::stol(ent.substr(1));
        if (code < 0x80) out += static_cast<char>(code);
        else out += '?';  // enough for tests
      } else {
        return absl::InvalidArgumentError("unknown entity &" + ent + ";");
      }
      k = semi;
    }
    return out;
  }

  absl::StatusOr<std::unique_ptr<XmlElement>> Element() {
    if (!Peek("<")) return Error("expected '<'");
    ++i_;
    auto e = std::make_unique<XmlElement>();
    e->tag = Name();
    if (e->tag.empty()) return Error("empty tag name");
    for (;;) {
      SkipSpace();
      if (Peek("/>")) {
        i_ += 2;
        return e;
      }
      if (Peek(">")) {
        ++i_;
        break;
      }
      const std::string name = Name();
      if (name.empty()) return Error("bad attribute in <" + e->tag + ">");
      SkipSpace();
      if (!Peek("=")) return Error("attribute " + name + " without '='");
      ++i_;
      SkipSpace();
      if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\'')) return Error("unquoted value");
      const char quote = s_[i_++];
      const auto end = s_.find(quote, i_);
      if (end == std::string::npos) return Error("unterminated attribute value");
      auto value = Decode(i_, end);
      if (!value.ok()) return Error(std::string(value.status().message()));
      if (!e->attributes.emplace(name, *value).second) return Error("duplicate attribute " + name);
      i_ = end + 1;
    }
    for (;;) {  // content
      const auto lt = s_.find('<', i_);
      if (lt == std::string::npos) return Error("unclosed <" + e->tag + ">");
      auto text = Decode(i_, lt);
      if (!text.ok()) return Error(std::string(text.status().message()));
      e->text += *text;
      i_ = lt;
      if (Peek("<!--")) {
        SkipMisc();
        continue;
      }
      if (Peek("</")) {
        i_ += 2;
        const std::string name = Name();
        SkipSpace();
        if (name != e->tag || !Peek(">")) return Error("</" + name + "> closes <" + e->tag + ">");
        ++i_;
        return e;
      }
      auto child = Element();
      if (!child.ok()) return child.status();
      e->children.push_back(*std::move(child));
    }
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

}  // namespace xml_internal

// Parses a whole document. Errors: kInvalidArgument with the offset.
inline absl::StatusOr<std::unique_ptr<XmlElement>> ParseXml(const std::string& text) {
  return xml_internal::Parser(text).Document();
}

}  // namespace cdr::testing

#endif  // CDR_TESTS_PLOT_SVG_XML_H_
