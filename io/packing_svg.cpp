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

// Where the picture lies in world coordinates and the sizes of its parts. SVG y runs down: world
// y maps to -y, so the frame spans [-y1, -y0], with the title band above it and the legend below.
struct Layout {
  double grain = 1.0;      // the unit w: the margins and the pixel scale
  double x0 = 0, y0 = 0;   // the frame's lower left corner, one grain outside the container
  double y1 = 0;           // its top
  double width = 0;
  double scale = 1.0;      // pixels per length unit
  double font = 1.0;
  double top = 0;          // of the whole picture, title included
  double total_h = 0;      // frame, title and legend
};

// The largest mobile diameter is the paper's unit w (1 for makeRod's default).
double grainWidth(const World& w) {
  const ParticleStore& p = w.particles;
  double grain = 0;
  for (int i = p.first_mobile; i < p.size(); ++i) grain = std::max(grain, 2 * w.shapes[p.shape[i]].radius);
  return grain > 0 ? grain : 1.0;
}

// Frame the container, not loose grains above it; without walls frame everything.
Box frameBox(const World& w, double grain) {
  const ParticleStore& p = w.particles;
  const int n = p.size();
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
  return box;
}

Layout layoutOf(const World& w, const SvgOptions& o) {
  Layout l;
  l.grain = grainWidth(w);
  const Box box = frameBox(w, l.grain);
  l.x0 = box.x0 - l.grain;
  l.y0 = box.y0 - l.grain;
  const double x1 = box.x1 + l.grain;
  l.y1 = box.y1 + l.grain;
  l.width = x1 - l.x0;
  const double height = l.y1 - l.y0;
  l.scale = o.pixels_per_width / l.grain;
  // Text stays readable (>= 12 px) on small pictures and grows with big ones.
  l.font = std::max(12.0 / l.scale, 0.02 * l.width);
  const double title_band = o.title.empty() ? 0.0 : 2.0 * l.font;
  const double legend_band = 3.4 * l.font;
  l.top = -l.y1 - title_band;
  l.total_h = height + title_band + legend_band;
  return l;
}

// The <svg> element's opening, the legend's hue gradient and the white background.
void appendHeader(std::string& out, const Layout& l) {
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\"";
  appendAttr(out, "width", l.width * l.scale);
  appendAttr(out, "height", l.total_h * l.scale);
  out += " viewBox=\"";
  appendNum(out, l.x0);
  out += ' ';
  appendNum(out, l.top);
  out += ' ';
  appendNum(out, l.width);
  out += ' ';
  appendNum(out, l.total_h);
  out += "\">\n";
  out += "<defs><linearGradient id=\"orientation-hue\" x1=\"0\" y1=\"0\" x2=\"1\" y2=\"0\">";
  // HSL to RGB is linear in hue within each 60-degree sector, so 7 stops are exact.
  for (int k = 0; k <= 6; ++k) {
    out += "<stop offset=\"";
    appendNum(out, k / 6.0);
    out += "\" stop-color=\"" + hslColor(60.0 * k, kLightness) + "\"/>";
  }
  out += "</linearGradient></defs>\n";
  appendRect(out, l.x0, l.top, l.width, l.total_h);
  out += " fill=\"white\"/>\n";
}

// The walls (gray, optional) and the mobile particles (by orientation) in a y-flipped group.
void appendParticles(std::string& out, const World& w, bool draw_walls) {
  const ParticleStore& p = w.particles;
  std::vector<Vec2> verts;
  out += "<g transform=\"scale(1,-1)\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  if (draw_walls && p.first_mobile > 0) {
    out += "<g id=\"walls\">\n";
    const std::string gray = "#808080";
    for (int i = 0; i < p.first_mobile; ++i) {
      worldVertices(w, i, verts);
      appendParticle(out, verts, w.shapes[p.shape[i]].radius, gray);
    }
    out += "</g>\n";
  }
  out += "<g id=\"particles\">\n";
  for (int i = p.first_mobile; i < p.size(); ++i) {
    worldVertices(w, i, verts);
    appendParticle(out, verts, w.shapes[p.shape[i]].radius, orientationColor(p.angle(i)));
  }
  out += "</g>\n</g>\n";
}

void appendTitle(std::string& out, const Layout& l, const std::string& title) {
  out += "<text";
  appendAttr(out, "x", l.x0 + 0.5 * l.width);
  appendAttr(out, "y", -l.y1 - 0.5 * l.font);
  appendAttr(out, "font-size", l.font);
  out += " font-family=\"sans-serif\" text-anchor=\"middle\">";
  appendXmlEscaped(out, title);
  out += "</text>\n";
}

// Below the picture: a hue bar over [0, pi) with its end values and caption.
void appendLegend(std::string& out, const Layout& l) {
  const double bar_x = l.x0 + l.grain;
  const double bar_w = std::min(l.width - 2 * l.grain, std::max(0.4 * l.width, 12 * l.font));
  const double bar_y = -l.y0 + 0.4 * l.font;
  out += "<g id=\"legend\" font-family=\"sans-serif\"";
  appendAttr(out, "font-size", l.font);
  out += ">\n";
  appendRect(out, bar_x, bar_y, bar_w, l.font);
  out += " fill=\"url(#orientation-hue)\" stroke=\"black\"";
  appendAttr(out, "stroke-width", 0.05 * l.font);
  out += "/>\n";
  const double label_y = bar_y + 2.2 * l.font;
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
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error("writePackingSvg: cannot open " + path + " for writing");
  file.write(text.data(), static_cast<std::streamsize>(text.size()));
  file.close();
  if (!file) throw std::runtime_error("writePackingSvg: failed writing " + path);
}

}  // namespace

void writePackingSvg(const World& w, const std::string& path, const SvgOptions& o) {
  if (!(o.pixels_per_width > 0) || !std::isfinite(o.pixels_per_width))
    throw std::invalid_argument("writePackingSvg: pixels_per_width must be finite and > 0");
  const Layout l = layoutOf(w, o);
  std::string out;
  out.reserve(static_cast<std::size_t>(w.particles.size()) * 96 + 2048);
  appendHeader(out, l);
  appendParticles(out, w, o.draw_walls);
  if (!o.title.empty()) appendTitle(out, l, o.title);
  appendLegend(out, l);
  writeText(path, out);
}

}  // namespace rods
