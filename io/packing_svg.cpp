#include "packing_svg.hpp"

#include "core_geometry.hpp"
#include "xml_escape.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace rods {
namespace {

// Fixed notation with at most 4 decimals and no trailing zeros: short files for 24000 grains
// while sub-pixel accurate at any sensible scale.
void appendNum(std::string& out, double v) {
  char buf[64];
  std::to_chars_result res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 4);
  char* end = res.ptr;
  if (res.ec != std::errc()) {  // only for absurd magnitudes; fall back to the shortest form
    end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  } else {
    while (end > buf && end[-1] == '0') --end;
    if (end > buf && end[-1] == '.') --end;
  }
  std::string_view s(buf, static_cast<std::size_t>(end - buf));
  if (s == "-0") s = "0";
  out.append(s);
}

void appendAttr(std::string& out, const char* name, double v) {
  out += ' ';
  out += name;
  out += "=\"";
  appendNum(out, v);
  out += '"';
}

// "<rect x=.. y=.. width=.. height=.." (the caller adds its style and closes it).
void appendRect(std::string& out, double x, double y, double width, double height) {
  out += "<rect";
  appendAttr(out, "x", x);
  appendAttr(out, "y", y);
  appendAttr(out, "width", width);
  appendAttr(out, "height", height);
}


// HSL (saturation 1) to "#rrggbb".
std::string hslColor(double hue_deg, double lightness) {
  const double c = (1.0 - std::abs(2.0 * lightness - 1.0));
  const double hp = std::fmod(hue_deg, 360.0) / 60.0;
  const double x = c * (1.0 - std::abs(std::fmod(hp, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  switch (std::clamp(static_cast<int>(hp), 0, 5)) {
    case 0: r = c; g = x; break;
    case 1: r = x; g = c; break;
    case 2: g = c; b = x; break;
    case 3: g = x; b = c; break;
    case 4: r = x; b = c; break;
    default: r = c; b = x; break;
  }
  const double m = lightness - c / 2;
  static const char* hex = "0123456789abcdef";
  std::string s = "#";
  for (double ch : {r, g, b}) {
    const int q = std::clamp(static_cast<int>(std::lround((ch + m) * 255.0)), 0, 255);
    s += hex[q >> 4];
    s += hex[q & 15];
  }
  return s;
}

constexpr double kLightness = 0.45;

std::string orientationColor(double theta) {
  return hslColor(wrappedOrientation(theta) / std::numbers::pi * 360.0, kLightness);
}

// One element per particle; coordinates are world coordinates (the enclosing group flips y).
void appendParticle(std::string& out, const std::vector<Vec2>& v, double radius,
                    const std::string& color) {
  if (v.size() == 1) {
    out += "<circle";
    appendAttr(out, "cx", v[0].x());
    appendAttr(out, "cy", v[0].y());
    appendAttr(out, "r", radius);
    out += " fill=\"" + color + "\"/>\n";
  } else if (v.size() == 2) {
    out += "<line";
    appendAttr(out, "x1", v[0].x());
    appendAttr(out, "y1", v[0].y());
    appendAttr(out, "x2", v[1].x());
    appendAttr(out, "y2", v[1].y());
    out += " stroke=\"" + color + "\"";
    appendAttr(out, "stroke-width", 2 * radius);
    out += "/>\n";
  } else if (v.size() >= 3) {
    out += "<path d=\"M";
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (k > 0) out += 'L';
      appendNum(out, v[k].x());
      out += ' ';
      appendNum(out, v[k].y());
    }
    out += "Z\" fill=\"" + color + "\" stroke=\"" + color + "\"";
    appendAttr(out, "stroke-width", 2 * radius);
    out += "/>\n";
  }
}

struct Box {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -x0, y1 = -x0;
  bool empty() const { return !(x0 <= x1 && y0 <= y1); }
  void add(const Vec2& p, double r) {
    x0 = std::min(x0, p.x() - r);
    x1 = std::max(x1, p.x() + r);
    y0 = std::min(y0, p.y() - r);
    y1 = std::max(y1, p.y() + r);
  }
};

}  // namespace

void writePackingSvg(const World& w, const std::string& path, const SvgOptions& o) {
  if (!(o.pixels_per_width > 0) || !std::isfinite(o.pixels_per_width))
    throw std::invalid_argument("writePackingSvg: pixels_per_width must be finite and > 0");
  const ParticleStore& p = w.particles;
  const int n = p.size();

  // Grain width sets the margin and the pixel scale; the largest mobile diameter is the
  // paper's unit w (1 for makeRod's default).
  double grain = 0;
  for (int i = p.first_mobile; i < n; ++i) grain = std::max(grain, 2 * w.shapes[p.shape[i]].radius);
  if (!(grain > 0)) grain = 1.0;

  // Frame the container, not loose grains above it; without walls frame everything.
  std::vector<Vec2> verts;
  Box box;
  const int frame_end = p.first_mobile > 0 ? p.first_mobile : n;
  for (int i = 0; i < frame_end; ++i) {
    worldVertices(w, i, verts);
    for (const Vec2& v : verts) box.add(v, w.shapes[p.shape[i]].radius);
  }
  if (box.empty()) box = Box{-0.5 * grain, -0.5 * grain, 0.5 * grain, 0.5 * grain};
  // Tall walls would leave the picture mostly empty: cut the frame a few widths above the highest
  // grain inside the walls' x-range.
  if (p.first_mobile > 0 && n > p.first_mobile) {
    double top = box.y0;
    for (int i = p.first_mobile; i < n; ++i) {
      worldVertices(w, i, verts);
      for (const Vec2& v : verts)
        if (v.x() >= box.x0 && v.x() <= box.x1) top = std::max(top, v.y() + w.shapes[p.shape[i]].radius);
    }
    box.y1 = std::min(box.y1, top + 2 * grain);
  }

  const double x0 = box.x0 - grain, x1 = box.x1 + grain;
  const double y0 = box.y0 - grain, y1 = box.y1 + grain;
  const double width = x1 - x0, height = y1 - y0;
  const double scale = o.pixels_per_width / grain;  // pixels per length unit
  // Text stays readable (>= 12 px) on small pictures and grows with big ones.
  const double font = std::max(12.0 / scale, 0.02 * width);
  const double title_band = o.title.empty() ? 0.0 : 2.0 * font;
  const double legend_band = 3.4 * font;
  // SVG y runs down: world y maps to -y, so the picture spans [-y1, -y0].
  const double top = -y1 - title_band;
  const double total_h = height + title_band + legend_band;

  std::string out;
  out.reserve(static_cast<std::size_t>(n) * 96 + 2048);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\"";
  appendAttr(out, "width", width * scale);
  appendAttr(out, "height", total_h * scale);
  out += " viewBox=\"";
  appendNum(out, x0);
  out += ' ';
  appendNum(out, top);
  out += ' ';
  appendNum(out, width);
  out += ' ';
  appendNum(out, total_h);
  out += "\">\n";
  out += "<defs><linearGradient id=\"orientation-hue\" x1=\"0\" y1=\"0\" x2=\"1\" y2=\"0\">";
  // HSL to RGB is linear in hue within each 60-degree sector, so 7 stops are exact.
  for (int k = 0; k <= 6; ++k) {
    out += "<stop offset=\"";
    appendNum(out, k / 6.0);
    out += "\" stop-color=\"" + hslColor(60.0 * k, kLightness) + "\"/>";
  }
  out += "</linearGradient></defs>\n";
  appendRect(out, x0, top, width, total_h);
  out += " fill=\"white\"/>\n";

  out += "<g transform=\"scale(1,-1)\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  if (o.draw_walls && p.first_mobile > 0) {
    out += "<g id=\"walls\">\n";
    const std::string gray = "#808080";
    for (int i = 0; i < p.first_mobile; ++i) {
      worldVertices(w, i, verts);
      appendParticle(out, verts, w.shapes[p.shape[i]].radius, gray);
    }
    out += "</g>\n";
  }
  out += "<g id=\"particles\">\n";
  for (int i = p.first_mobile; i < n; ++i) {
    worldVertices(w, i, verts);
    appendParticle(out, verts, w.shapes[p.shape[i]].radius, orientationColor(p.angle(i)));
  }
  out += "</g>\n</g>\n";

  if (!o.title.empty()) {
    out += "<text";
    appendAttr(out, "x", x0 + 0.5 * width);
    appendAttr(out, "y", -y1 - 0.5 * font);
    appendAttr(out, "font-size", font);
    out += " font-family=\"sans-serif\" text-anchor=\"middle\">";
    appendXmlEscaped(out, o.title);
    out += "</text>\n";
  }

  // Legend below the picture: hue bar over [0, pi) with its end values and caption.
  const double bar_x = x0 + grain;
  const double bar_w = std::min(width - 2 * grain, std::max(0.4 * width, 12 * font));
  const double bar_y = -y0 + 0.4 * font;
  out += "<g id=\"legend\" font-family=\"sans-serif\"";
  appendAttr(out, "font-size", font);
  out += ">\n";
  appendRect(out, bar_x, bar_y, bar_w, font);
  out += " fill=\"url(#orientation-hue)\" stroke=\"black\"";
  appendAttr(out, "stroke-width", 0.05 * font);
  out += "/>\n";
  const double label_y = bar_y + 2.2 * font;
  out += "<text";
  appendAttr(out, "x", bar_x);
  appendAttr(out, "y", label_y);
  out += " text-anchor=\"start\">0</text>\n<text";
  appendAttr(out, "x", bar_x + 0.5 * bar_w);
  appendAttr(out, "y", label_y);
  out += " text-anchor=\"middle\">orientation 0..pi</text>\n<text";
  appendAttr(out, "x", bar_x + bar_w);
  appendAttr(out, "y", label_y);
  out += " text-anchor=\"end\">&#960;</text>\n</g>\n</svg>\n";

  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error("writePackingSvg: cannot open " + path + " for writing");
  file.write(out.data(), static_cast<std::streamsize>(out.size()));
  file.close();
  if (!file) throw std::runtime_error("writePackingSvg: failed writing " + path);
}

}  // namespace rods
