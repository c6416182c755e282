#include "clients/plot/svg_writer.h"

#include <cmath>
#include <cstdio>

namespace cdr::plot {

std::string XmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') break;
        out += c;
    }
  }
  return out;
}

std::string Num(double value, int decimals) {
  if (!std::isfinite(value)) return "0";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

SvgWriter::SvgWriter(double width_px, double height_px) {
  out_ = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  Open("svg", {{"xmlns", "http://www.w3.org/2000/svg"},
               {"width", Num(width_px, 0)},
               {"height", Num(height_px, 0)},
               {"viewBox", "0 0 " + Num(width_px, 0) + " " + Num(height_px, 0)},
               {"font-family", "DejaVu Sans, Arial, sans-serif"}});
}

void SvgWriter::Start(std::string_view tag, Attributes attributes) {
  out_ += std::string(open_.size(), ' ');
  out_ += '<';
  out_ += tag;
  for (const auto& [name, value] : attributes) {
    out_ += ' ';
    out_ += name;
    out_ += "=\"";
    out_ += XmlEscape(value);
    out_ += '"';
  }
}

void SvgWriter::Open(std::string_view tag, Attributes attributes) {
  Start(tag, attributes);
  out_ += ">\n";
  open_.emplace_back(tag);
}

void SvgWriter::Close() {
  out_ += std::string(open_.size() - 1, ' ') + "</" + open_.back() + ">\n";
  open_.pop_back();
}

void SvgWriter::Empty(std::string_view tag, Attributes attributes) {
  Start(tag, attributes);
  out_ += "/>\n";
}

void SvgWriter::Text(std::string_view tag, Attributes attributes, std::string_view text) {
  Start(tag, attributes);
  out_ += '>';
  out_ += XmlEscape(text);
  out_ += "</";
  out_ += tag;
  out_ += ">\n";
}

std::string SvgWriter::Finish() {
  while (!open_.empty()) Close();
  std::string out = std::move(out_);
  out_.clear();
  return out;
}

}  // namespace cdr::plot
