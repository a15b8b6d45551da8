#include "xdmf_writer.hpp"

#include "xml_escape.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rods {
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

void appendDataItem(std::ostringstream& out, const std::string& dims, const char* number_type,
                    int precision, const std::string& ref) {
  out << "          <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << number_type
      << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << ref << "</DataItem>\n";
}

}  // namespace

void writeXdmf(const std::string& xdmf_path, const std::string& h5_file_name,
               const std::vector<XdmfSnapshot>& snapshots) {
  const std::string file = xmlEscaped(h5_file_name);
  std::ostringstream out;
  out << "<?xml version=\"1.0\" ?>\n"
      << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"2.0\">\n"
      << "  <Domain>\n"
      << "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const XdmfSnapshot& s : snapshots) {
    const std::string g = xmlEscaped(normalizedGroup(s.group));
    const std::string n = std::to_string(s.count);
    const std::string n2 = n + " 2";
    out << "      <Grid Name=\"" << g.substr(1) << "\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << exactNumber(s.time) << "\"/>\n"
        // Points need no connectivity: Polyvertex with one node per element is implicit.
        << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
        << "\" NodesPerElement=\"1\"/>\n"
        << "        <Geometry GeometryType=\"XY\">\n";
    appendDataItem(out, n2, "Float", 8, file + ":" + g + "/position");
    out << "        </Geometry>\n";
    struct Attr {
      const char* name;
      const char* type;
      const char* number_type;
      int precision;
      bool two_columns;
    };
    static const Attr kAttrs[] = {{"theta", "Scalar", "Float", 8, false},
                                  {"omega", "Scalar", "Float", 8, false},
                                  {"aspect_ratio", "Scalar", "Float", 8, false},
                                  {"id", "Scalar", "UInt", 4, false},
                                  {"velocity", "Matrix", "Float", 8, true}};
    for (const Attr& a : kAttrs) {
      out << "        <Attribute Name=\"" << a.name << "\" AttributeType=\"" << a.type
          << "\" Center=\"Node\">\n";
      appendDataItem(out, a.two_columns ? n2 : n, a.number_type, a.precision,
                     file + ":" + g + "/" + a.name);
      out << "        </Attribute>\n";
    }
    out << "      </Grid>\n";
  }
  out << "    </Grid>\n  </Domain>\n</Xdmf>\n";

  const std::string text = out.str();
  const std::string tmp = xdmf_path + ".tmp";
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
  if (std::rename(tmp.c_str(), xdmf_path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("writeXdmf: cannot rename " + tmp + " to " + xdmf_path);
  }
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
