#pragma once
// XML text and attribute escaping, shared by the SVG and XDMF writers.
#include <string>

namespace rods {

inline void appendXmlEscaped(std::string& out, const std::string& text) {
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
}

inline std::string xmlEscaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  appendXmlEscaped(out, text);
  return out;
}

}  // namespace rods
