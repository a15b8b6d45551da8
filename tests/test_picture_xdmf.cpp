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

// The picture's frame, header, title and legend as written, to the character: a change to the
// writer that moves or reformats any of them shows here. The frame is cut 2 grain widths above
// the highest grain (the triangle's top at y = 20.98), plus one width of margin: y up to 23.98.
TEST_CASE("packing SVG frame, title and legend lines", "[io][svg]") {
  const auto path = scratchDir() / "lines.svg";
  SvgOptions o;
  o.title = "d = 5 & friends";
  writePackingSvg(smallPacking(), path.string(), o);
  std::vector<std::string> lines;
  {
    std::istringstream in(slurp(path));
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  REQUIRE(lines.size() == 26);
  CHECK(lines[0] == "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
  // The frame 55 x 25.98 (the floor's bottom at y = -1, one width of margin), a title band of 2
  // font sizes above and a legend band of 3.4 below; the font is 12 px at 4 px per width: 3.
  CHECK(lines[1] == "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"220\" height=\"168.7261\" "
                    "viewBox=\"-2.5 -29.9815 55 42.1815\">");
  CHECK(lines[2] == "<defs><linearGradient id=\"orientation-hue\" x1=\"0\" y1=\"0\" x2=\"1\" y2=\"0\">"
                    "<stop offset=\"0\" stop-color=\"#e60000\"/><stop offset=\"0.1667\" stop-color=\"#e6e600\"/>"
                    "<stop offset=\"0.3333\" stop-color=\"#00e600\"/><stop offset=\"0.5\" stop-color=\"#00e6e6\"/>"
                    "<stop offset=\"0.6667\" stop-color=\"#0000e6\"/><stop offset=\"0.8333\" stop-color=\"#e600e6\"/>"
                    "<stop offset=\"1\" stop-color=\"#e60000\"/></linearGradient></defs>");
  CHECK(lines[3] == "<rect x=\"-2.5\" y=\"-29.9815\" width=\"55\" height=\"42.1815\" fill=\"white\"/>");
  CHECK(lines[4] == "<g transform=\"scale(1,-1)\" stroke-linecap=\"round\" stroke-linejoin=\"round\">");
  CHECK(lines[5] == "<g id=\"walls\">");
  CHECK(lines[10] == "<g id=\"particles\">");
  CHECK(lines[14] == "<circle cx=\"40\" cy=\"5\" r=\"0.5\" fill=\"#e68300\"/>");
  CHECK(lines[15] == "<path d=\"M25.2074 19.0486L26.288 20.7315L23.5244 20.1292Z\" fill=\"#15e600\" "
                     "stroke=\"#15e600\" stroke-width=\"0.5\"/>");
  CHECK(lines[18] == "<text x=\"25\" y=\"-25.4815\" font-size=\"3\" font-family=\"sans-serif\" "
                     "text-anchor=\"middle\">d = 5 &amp; friends</text>");
  const std::vector<std::string> legend(lines.begin() + 19, lines.end());
  CHECK(legend == std::vector<std::string>{
                      "<g id=\"legend\" font-family=\"sans-serif\" font-size=\"3\">",
                      "<rect x=\"-1.5\" y=\"3.2\" width=\"36\" height=\"3\" fill=\"url(#orientation-hue)\" "
                      "stroke=\"black\" stroke-width=\"0.15\"/>",
                      "<text x=\"-1.5\" y=\"9.8\" text-anchor=\"start\">0</text>",
                      "<text x=\"16.5\" y=\"9.8\" text-anchor=\"middle\">orientation 0..pi</text>",
                      "<text x=\"34.5\" y=\"9.8\" text-anchor=\"end\">&#960;</text>",
                      "</g>",
                      "</svg>"});

  SECTION("without a title the picture starts at the frame") {
    writePackingSvg(smallPacking(), path.string());
    CHECK_THAT(slurp(path), Catch::Contains("width=\"220\" height=\"144.7261\" viewBox=\"-2.5 -23.9815 55 36.1815\">"));
    CHECK(slurp(path).find("<text x=\"25\"") == std::string::npos);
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

TEST_CASE("XDMF index: rods as lines per snapshot, walls and the contact network", "[io][xdmf]") {
  const auto path = scratchDir() / "run.xdmf";
  XdmfIndex index;
  index.snapshots = {{"/snapshots/000000", 0.0, 0, 0, 0},      // nothing inserted yet: left out
                     {"snapshots/000001", 0.25, 10, 20, 40},   // 10 rods
                     {"/old", 0.5, 12},                        // an older run file: no core/
                     {"/final", 1.0, 12, 25, 49}};             // 11 rods and a triangle
  index.walls = {"/final/walls", 3, 6, 12};
  index.contacts = {"/final/contacts", 7};
  writeXdmf(path.string(), "run.h5", index);
  const std::string xml = slurp(path);

  CHECK(!std::filesystem::exists(path.string() + ".tmp"));
  CHECK(xml.find("CollectionType=\"Temporal\"") != std::string::npos);
  CHECK(countOf(xml, "<Time ") == 3);
  CHECK(xml.find("<Time Value=\"0\"/>") == std::string::npos);
  CHECK(xml.find("<Time Value=\"0.25\"/>") != std::string::npos);
  CHECK(xml.find("<Time Value=\"1\"/>") != std::string::npos);
  // Snapshots with cores: Mixed cells from core/cells, float32 points, radius on the points.
  CHECK(countOf(xml, "TopologyType=\"Mixed\"") == 3);  // two snapshots and the walls
  CHECK(xml.find("TopologyType=\"Mixed\" NumberOfElements=\"10\"") != std::string::npos);
  CHECK(xml.find("<DataItem Dimensions=\"40\" NumberType=\"UInt\" Precision=\"4\" Format=\"HDF\">"
                 "run.h5:/snapshots/000001/core/cells</DataItem>") != std::string::npos);
  CHECK(xml.find("<DataItem Dimensions=\"20 2\" NumberType=\"Float\" Precision=\"4\" Format=\"HDF\">"
                 "run.h5:/snapshots/000001/core/points</DataItem>") != std::string::npos);
  CHECK(countOf(xml, "<Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">") == 3);
  CHECK(countOf(xml, "<Attribute Name=\"orientation\" AttributeType=\"Scalar\" Center=\"Cell\">") == 2);
  CHECK(countOf(xml, "<Attribute Name=\"theta\" AttributeType=\"Scalar\" Center=\"Cell\">") == 2);
  // The old snapshot stays a cloud of centres with its data on the points.
  CHECK(xml.find("TopologyType=\"Polyvertex\" NumberOfElements=\"12\"") != std::string::npos);
  CHECK(countOf(xml, "<Attribute Name=\"theta\" AttributeType=\"Scalar\" Center=\"Node\">") == 1);
  CHECK(countOf(xml, "AttributeType=\"Matrix\"") == 3 + 1);  // velocity x 3, the contact force
  // Walls and contacts are grids of their own, without time.
  CHECK(xml.find("<Grid Name=\"walls\" GridType=\"Uniform\">") != std::string::npos);
  CHECK(xml.find("<Grid Name=\"contacts\" GridType=\"Uniform\">") != std::string::npos);
  CHECK(xml.find("TopologyType=\"Polyline\" NumberOfElements=\"7\" NodesPerElement=\"3\"") != std::string::npos);
  CHECK(xml.find("Dimensions=\"21 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
                 "run.h5:/final/contacts/network_points") != std::string::npos);
  CHECK(xml.find("NumberType=\"UChar\" Precision=\"1\" Format=\"HDF\">run.h5:/final/contacts/cohesive") !=
        std::string::npos);

  std::vector<std::string> expected;
  for (const char* g : {"/snapshots/000001", "/final"}) {
    for (const char* d : {"core/cells", "core/points", "core/radius", "core/orientation", "theta", "omega",
                          "aspect_ratio", "id", "velocity"})
      expected.push_back(std::string(g) + "/" + d);
  }
  for (const char* d : {"position", "velocity", "theta", "omega", "aspect_ratio", "id"})
    expected.push_back(std::string("/old/") + d);
  for (const char* d : {"cells", "points", "radius"}) expected.push_back(std::string("/final/walls/core/") + d);
  for (const char* d : {"network_cells", "network_points", "normal_force", "tangential_force", "cohesive",
                        "overlap", "a", "b", "force"})
    expected.push_back(std::string("/final/contacts/") + d);
  std::vector<std::string> got = xdmfReferencedDatasets(path.string());
  std::sort(expected.begin(), expected.end());
  std::sort(got.begin(), got.end());
  CHECK(got == expected);

  SECTION("no walls and no contacts: no grids for them") {
    index.walls.count = 0;
    index.contacts.count = 0;
    writeXdmf(path.string(), "run.h5", index);
    const std::string bare = slurp(path);
    CHECK(bare.find("Name=\"walls\"") == std::string::npos);
    CHECK(bare.find("Name=\"contacts\"") == std::string::npos);
    CHECK(countOf(bare, "<Time ") == 3);
  }
}

TEST_CASE("XDMF writer rejects bad input and reports an unwritable path", "[io][xdmf]") {
  const std::string bad = "/nonexistent-dir/run.xdmf";
  const XdmfIndex one{{{"/s", 0.0, 1}}, {}, {}};
  CHECK_THROWS_AS(writeXdmf(bad, "run.h5", one), std::runtime_error);
  CHECK_THROWS_WITH(writeXdmf(bad, "run.h5", one), Catch::Contains(bad));
  const XdmfIndex unnamed{{{"", 0.0, 0}}, {}, {}};
  CHECK_THROWS_AS(writeXdmf((scratchDir() / "e.xdmf").string(), "run.h5", unnamed), std::invalid_argument);
  const XdmfIndex unnamed_walls{{}, {"", 3, 6, 12}, {}};
  CHECK_THROWS_AS(writeXdmf((scratchDir() / "e.xdmf").string(), "run.h5", unnamed_walls), std::invalid_argument);
  CHECK_THROWS_AS(xdmfReferencedDatasets(bad), std::runtime_error);
}
