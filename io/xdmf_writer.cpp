#include "xdmf_writer.hpp"

#include "run_schema.hpp"
#include "xml_escape.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rods {

namespace rs = run_schema;
namespace {

std::string unescapeXml(const std::string& text) {
  static const std::pair<const char*, char> kEntities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    bool matched = false;
    if (text[i] == '&') {
      for (const auto& [entity, ch] : kEntities) {
        if (text.compare(i, std::char_traits<char>::length(entity), entity) == 0) {
          out += ch;
          i += std::char_traits<char>::length(entity);
          matched = true;
          break;
        }
      }
    }
    if (!matched) out += text[i++];
  }
  return out;
}

// Shortest text that reads back to the same double: times must match the HDF5 side exactly.
std::string exactNumber(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string normalizedGroup(const std::string& group) {
  std::string g = group;
  while (g.size() > 1 && g.back() == '/') g.pop_back();
  if (g.empty() || g == "/")
    throw std::invalid_argument("writeXdmf: snapshot group name must not be empty");
  if (g.front() != '/') g.insert(g.begin(), '/');
  return g;
}

// How a dataset's numbers are stored, as XDMF names them.
struct NumberFormat {
  const char* type;
  int precision;
};
constexpr NumberFormat kFloat64{"Float", 8}, kFloat32{"Float", 4}, kUInt32{"UInt", 4}, kUInt8{"UChar", 1};

// Appends the grids of one XDMF file, all referring to datasets of one HDF5 file.
class GridText {
 public:
  explicit GridText(const std::string& h5_file_name) : file_(xmlEscaped(h5_file_name)) {}
  std::ostringstream out;

  void dataItem(const std::string& dims, NumberFormat f, const std::string& dataset) {
    out << "          <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << f.type << "\" Precision=\""
        << f.precision << "\" Format=\"HDF\">" << file_ << ":" << xmlEscaped(dataset) << "</DataItem>\n";
  }
  // Mixed cells from a connectivity dataset of `values` numbers.
  void mixedTopology(std::size_t cells, std::size_t values, const std::string& dataset) {
    out << "        <Topology TopologyType=\"Mixed\" NumberOfElements=\"" << cells << "\">\n";
    dataItem(std::to_string(values), kUInt32, dataset);
    out << "        </Topology>\n";
  }
  void polylineTopology(std::size_t cells, int nodes, const std::string& dataset) {
    out << "        <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << cells << "\" NodesPerElement=\""
        << nodes << "\">\n";
    dataItem(std::to_string(cells) + " " + std::to_string(nodes), kUInt32, dataset);
    out << "        </Topology>\n";
  }
  void geometry(std::size_t points, NumberFormat f, const std::string& dataset) {
    out << "        <Geometry GeometryType=\"XY\">\n";
    dataItem(std::to_string(points) + " 2", f, dataset);
    out << "        </Geometry>\n";
  }
  // A 1-column dataset as a Scalar, a 2-column one as a Matrix (XDMF vectors need 3
  // components; a 2-column matrix shows as a 2-component array).
  void attribute(const char* name, const char* center, std::size_t rows, bool two_columns, NumberFormat f,
                 const std::string& dataset) {
    out << "        <Attribute Name=\"" << name << "\" AttributeType=\"" << (two_columns ? "Matrix" : "Scalar")
        << "\" Center=\"" << center << "\">\n";
    dataItem(std::to_string(rows) + (two_columns ? " 2" : ""), f, dataset);
    out << "        </Attribute>\n";
  }

 private:
  std::string file_;
};

// The per-particle datasets every snapshot holds.
void particleAttributes(GridText& t, const char* center, const std::string& g, std::size_t n) {
  t.attribute("theta", center, n, false, kFloat64, schemaPath(g, rs::kTheta));
  t.attribute("omega", center, n, false, kFloat64, schemaPath(g, rs::kOmega));
  t.attribute("aspect_ratio", center, n, false, kFloat64, schemaPath(g, rs::kAspectRatio));
  t.attribute("id", center, n, false, kUInt32, schemaPath(g, rs::kId));
  t.attribute("velocity", center, n, true, kFloat64, schemaPath(g, rs::kVelocity));
}

void coreGrid(GridText& t, const std::string& g, std::size_t n, std::size_t points, std::size_t cells) {
  t.mixedTopology(n, cells, schemaPath(schemaPath(g, rs::kCore), rs::kCoreCells));
  t.geometry(points, kFloat32, schemaPath(schemaPath(g, rs::kCore), rs::kCorePoints));
  t.attribute("radius", "Node", points, false, kFloat32, schemaPath(schemaPath(g, rs::kCore), rs::kCoreRadius));
}

void snapshotGrid(GridText& t, const XdmfSnapshot& s, const std::string& g) {
  t.out << "      <Grid Name=\"" << xmlEscaped(g.substr(1)) << "\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << exactNumber(s.time) << "\"/>\n";
  if (s.core_points > 0) {
    coreGrid(t, g, s.count, s.core_points, s.core_cells);
    t.attribute("orientation", "Cell", s.count, false, kFloat32, schemaPath(schemaPath(g, rs::kCore), rs::kCoreOrientation));
    particleAttributes(t, "Cell", g, s.count);
  } else {
    // Points need no connectivity: Polyvertex with one node per element is implicit.
    t.out << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << s.count
          << "\" NodesPerElement=\"1\"/>\n";
    t.geometry(s.count, kFloat64, schemaPath(g, rs::kPosition));
    particleAttributes(t, "Node", g, s.count);
  }
  t.out << "      </Grid>\n";
}

void wallsGrid(GridText& t, const XdmfWalls& w) {
  const std::string g = normalizedGroup(w.group);
  t.out << "    <Grid Name=\"walls\" GridType=\"Uniform\">\n";
  coreGrid(t, g, w.count, w.core_points, w.core_cells);
  t.out << "    </Grid>\n";
}

void contactsGrid(GridText& t, const XdmfNetwork& c) {
  const std::string g = normalizedGroup(c.group);
  const std::size_t m = c.count;
  t.out << "    <Grid Name=\"contacts\" GridType=\"Uniform\">\n";
  t.polylineTopology(m, 3, schemaPath(g, rs::kNetworkCells));
  t.geometry(3 * m, kFloat64, schemaPath(g, rs::kNetworkPoints));
  t.attribute("normal_force", "Cell", m, false, kFloat64, schemaPath(g, rs::kNetworkNormalForce));
  t.attribute("tangential_force", "Cell", m, false, kFloat64, schemaPath(g, rs::kNetworkTangentialForce));
  t.attribute("cohesive", "Cell", m, false, kUInt8, schemaPath(g, rs::kNetworkCohesive));
  t.attribute("overlap", "Cell", m, false, kFloat64, schemaPath(g, rs::kContactOverlap));
  t.attribute("a", "Cell", m, false, kUInt32, schemaPath(g, rs::kContactA));
  t.attribute("b", "Cell", m, false, kUInt32, schemaPath(g, rs::kContactB));
  t.attribute("force", "Cell", m, true, kFloat64, schemaPath(g, rs::kContactForce));
  t.out << "    </Grid>\n";
}

void writeAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("writeXdmf: cannot open " + tmp + " for writing");
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    f.close();
    if (!f) {
      std::remove(tmp.c_str());
      throw std::runtime_error("writeXdmf: failed writing " + tmp);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("writeXdmf: cannot rename " + tmp + " to " + path);
  }
}

}  // namespace

void writeXdmf(const std::string& xdmf_path, const std::string& h5_file_name, const XdmfIndex& index) {
  GridText t(h5_file_name);
  t.out << "<?xml version=\"1.0\" ?>\n"
        << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
        << "<Xdmf Version=\"2.0\">\n"
        << "  <Domain>\n"
        << "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const XdmfSnapshot& s : index.snapshots) {
    const std::string g = normalizedGroup(s.group);  // a bad name is an error even where left out
    if (s.count > 0) snapshotGrid(t, s, g);
  }
  t.out << "    </Grid>\n";
  if (index.walls.count > 0) wallsGrid(t, index.walls);
  if (index.contacts.count > 0) contactsGrid(t, index.contacts);
  t.out << "  </Domain>\n</Xdmf>\n";
  writeAtomically(xdmf_path, t.out.str());
}

std::vector<std::string> xdmfReferencedDatasets(const std::string& xdmf_path) {
  std::ifstream in(xdmf_path, std::ios::binary);
  if (!in) throw std::runtime_error("xdmfReferencedDatasets: cannot read " + xdmf_path);
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();

  std::vector<std::string> paths;
  const std::string open = "<DataItem", close = "</DataItem>";
  for (std::size_t pos = text.find(open); pos != std::string::npos;
       pos = text.find(open, pos + open.size())) {
    const std::size_t tag_end = text.find('>', pos);
    if (tag_end == std::string::npos) break;
    const std::string tag = text.substr(pos, tag_end - pos);
    if (tag.back() == '/' || tag.find("Format=\"HDF\"") == std::string::npos) continue;
    const std::size_t body_end = text.find(close, tag_end);
    if (body_end == std::string::npos) break;
    std::string ref = unescapeXml(text.substr(tag_end + 1, body_end - tag_end - 1));
    const auto first = ref.find_first_not_of(" \t\r\n");
    const auto last = ref.find_last_not_of(" \t\r\n");
    ref = first == std::string::npos ? std::string() : ref.substr(first, last - first + 1);
    // The dataset path is absolute, so the split is at the first ":/"; a bare "file:path"
    // reference falls back to the last ':'.
    std::size_t colon = ref.find(":/");
    if (colon == std::string::npos) colon = ref.rfind(':');
    if (colon == std::string::npos) continue;  // not a file:path reference
    paths.push_back(ref.substr(colon + 1));
    pos = body_end;
  }
  return paths;
}

}  // namespace rods
