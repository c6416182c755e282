// A minimal SVG/XML writer: elements with escaped attribute values and text,
// closed in order, numbers printed compactly. It promises well-formed XML for
// any input strings (invalid control characters are dropped).
#ifndef CDR_CLIENTS_PLOT_SVG_WRITER_H_
#define CDR_CLIENTS_PLOT_SVG_WRITER_H_

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cdr::plot {

// `text` with & < > " ' replaced by entities and the characters XML 1.0 forbids
// (C0 controls other than tab, newline, carriage return) removed.
std::string XmlEscape(std::string_view text);

// A number for an attribute: at most `decimals` decimals, trailing zeros and
// "-0" removed ("12.5", "3", "-0.25").
std::string Num(double value, int decimals = 2);

using Attributes = std::initializer_list<std::pair<std::string_view, std::string>>;

class SvgWriter {
 public:
  // Starts a document of the given pixel size (viewBox 0 0 width height).
  SvgWriter(double width_px, double height_px);

  // <tag a="v" ...> ; stays open until Close().
  void Open(std::string_view tag, Attributes attributes = {});
  // Closes the innermost open element. REQUIRES: one is open.
  void Close();
  // <tag a="v" .../>
  void Empty(std::string_view tag, Attributes attributes = {});
  // <tag a="v" ...>text</tag>, text escaped.
  void Text(std::string_view tag, Attributes attributes, std::string_view text);

  // Closes every open element and the document; returns the SVG text. The
  // writer is left empty.
  std::string Finish();

 private:
  void Start(std::string_view tag, Attributes attributes);
  std::string out_;
  std::vector<std::string> open_;
};

}  // namespace cdr::plot

#endif  // CDR_CLIENTS_PLOT_SVG_WRITER_H_
