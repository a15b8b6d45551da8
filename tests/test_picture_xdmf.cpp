// Packing picture (SVG) and XDMF index: structure of the written files, not their looks.
#include "test_dir.hpp"
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "packing_svg.hpp"
#include "xdmf_writer.hpp"

using namespace rods;

namespace {

std::filesystem::path scratchDir() {
  const auto dir = rods::test::scratchDir("rods_test_picture_xdmf");
  std::filesystem::create_directories(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t countOf(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1))
    ++n;
  return n;
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// Box 50 x 40 (3 walls), three rods of d = 5, one disk and one triangle.
World smallPacking() {
  World w;
  addBox(w, 50, 40);
  const auto rod = w.addShape(makeRod(5));
  const auto disk = w.addShape(makeRod(1));
  const auto tri = w.addShape(makeSpheropolygon({Vec2(0, 0), Vec2(2, 0), Vec2(0, 2)}, 0.25));
  w.addParticle(rod, Vec2(10, 5), 0.0);
  w.addParticle(rod, Vec2(20, 5), std::numbers::pi / 2);
  w.addParticle(rod, Vec2(30, 5), -std::numbers::pi / 2);  // same colour as +pi/2
  w.addParticle(disk, Vec2(40, 5), 0.3);
  w.addParticle(tri, Vec2(25, 20), 1.0);
  return w;
}

}  // namespace

TEST_CASE("packing SVG has one element per particle, gray walls and a legend", "[io][svg]") {
  const World w = smallPacking();
  const auto path = scratchDir() / "packing.svg";
  SvgOptions o;
  o.title = "d = 5 & friends";
  writePackingSvg(w, path.string(), o);
  const std::string svg = slurp(path);

  CHECK((startsWith(svg, "<svg") || startsWith(svg, "<?xml")));
  CHECK(svg.find("</svg>") != std::string::npos);
  // Three mobile rods plus three rod-shaped walls; the disk and triangle have their own elements.
  CHECK(countOf(svg, "<line ") == 3 + 3);
  CHECK(countOf(svg, "<circle") == 1);
  CHECK(countOf(svg, "<path") == 1);
  CHECK(countOf(svg, "stroke=\"#808080\"") == 3);
  CHECK(svg.find("stroke-linecap=\"round\"") != std::string::npos);
  // Rod of d = 5 at (10, 5), angle 0: core from x = 8 to 12, width 1, hue 0 (red).
  CHECK(svg.find("<line x1=\"8\" y1=\"5\" x2=\"12\" y2=\"5\" stroke=\"#e60000\" "
                 "stroke-width=\"1\"/>") != std::string::npos);
  // theta = pi/2 and -pi/2 are the same orientation: hue 180 (cyan), twice.
  CHECK(countOf(svg, "stroke=\"#00e6e6\"") == 2);
  // y up: the picture is flipped.
  CHECK(svg.find("scale(1,-1)") != std::string::npos);
  // Walls span x in [-1.5, 51.5]; one grain width of margin; 4 px per width.
  CHECK(svg.find("viewBox=\"-2.5 ") != std::string::npos);
  CHECK(svg.find("width=\"220\"") != std::string::npos);
  CHECK(svg.find("orientation 0..pi") != std::string::npos);
  CHECK(svg.find("url(#orientation-hue)") != std::string::npos);
  CHECK(svg.find("d = 5 &amp; friends") != std::string::npos);

  SECTION("walls can be left out") {
    o.draw_walls = false;
    writePackingSvg(w, path.string(), o);
    const std::string bare = slurp(path);
    CHECK(countOf(bare, "<line ") == 3);
    CHECK(countOf(bare, "#808080") == 0);
  }
}

TEST_CASE("packing SVG reports an unwritable path", "[io][svg]") {
  const World w = smallPacking();
  const std::string bad = "/nonexistent-dir/x.svg";
  CHECK_THROWS_AS(writePackingSvg(w, bad), std::runtime_error);
  CHECK_THROWS_WITH(writePackingSvg(w, bad), Catch::Contains(bad));
  SvgOptions o;
  o.pixels_per_width = 0;
  CHECK_THROWS_AS(writePackingSvg(w, (scratchDir() / "zero.svg").string(), o),
                  std::invalid_argument);
}

TEST_CASE("XDMF temporal collection references every snapshot dataset", "[io][xdmf]") {
  const auto path = scratchDir() / "run.xdmf";
  const std::vector<XdmfSnapshot> snaps = {{"/step_00000000", 0.0, 10},
                                           {"step_00000100", 0.25, 12}};
  writeXdmf(path.string(), "run.h5", snaps);
  const std::string xml = slurp(path);

  CHECK(!std::filesystem::exists(path.string() + ".tmp"));
  CHECK(xml.find("CollectionType=\"Temporal\"") != std::string::npos);
  CHECK(countOf(xml, "<Time ") == 2);
  CHECK(xml.find("<Time Value=\"0\"/>") != std::string::npos);
  CHECK(xml.find("<Time Value=\"0.25\"/>") != std::string::npos);
  CHECK(xml.find("NumberOfElements=\"10\"") != std::string::npos);
  CHECK(xml.find("NumberOfElements=\"12\"") != std::string::npos);
  CHECK(xml.find("run.h5:/step_00000100/position") != std::string::npos);
  CHECK(countOf(xml, "GeometryType=\"XY\"") == 2);
  CHECK(countOf(xml, "AttributeType=\"Matrix\"") == 2);

  std::vector<std::string> expected;
  for (const char* g : {"/step_00000000", "/step_00000100"})
    for (const char* d : {"position", "velocity", "theta", "omega", "aspect_ratio", "id"})
      expected.push_back(std::string(g) + "/" + d);
  std::vector<std::string> got = xdmfReferencedDatasets(path.string());
  std::sort(expected.begin(), expected.end());
  std::sort(got.begin(), got.end());
  CHECK(got == expected);
}

TEST_CASE("XDMF writer rejects bad input and reports an unwritable path", "[io][xdmf]") {
  const std::string bad = "/nonexistent-dir/run.xdmf";
  CHECK_THROWS_AS(writeXdmf(bad, "run.h5", {{"/s", 0.0, 1}}), std::runtime_error);
  CHECK_THROWS_WITH(writeXdmf(bad, "run.h5", {{"/s", 0.0, 1}}), Catch::Contains(bad));
  CHECK_THROWS_AS(writeXdmf((scratchDir() / "e.xdmf").string(), "run.h5", {{"", 0.0, 1}}),
                  std::invalid_argument);
  CHECK_THROWS_AS(xdmfReferencedDatasets(bad), std::runtime_error);
}
