// The campaign file: parsed, validated, and the grid points it names.
#include "campaign_spec.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "averaging.hpp"
#include "toml_parse.hpp"

namespace rods {

namespace fs = std::filesystem;

namespace {

// The shortest decimal that reads back as the same double, always a TOML float ("1" would be
// an integer).
std::string tomlReal(double x) {
  char b[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, x);
    if (std::strtod(b, nullptr) == x) break;
  }
  std::string s = b;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// Short form for folder names: 2, 2.5, 0, 500, 1e3, 2.5e4.
}  // namespace

std::string compactNumber(double x) {
  char b[40];
  if (std::abs(x) >= 1000) {
    std::snprintf(b, sizeof b, "%.9e", x);
    std::string s = b;
    const std::size_t e = s.find('e');
    std::string mant = s.substr(0, e);
    mant.erase(mant.find_last_not_of('0') + 1);
    if (mant.back() == '.') mant.pop_back();
    return mant + "e" + std::to_string(std::stoi(s.substr(e + 1)));
  }
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}

namespace {

std::string show(const toml::node& n) {
  std::ostringstream s;
  n.visit([&](const auto& v) { s << v; });
  return s.str();
}

// "--set: key = v: why" from SceneConfig::set, without its "--set: " (we name the source).
std::string reason(const ConfigError& e) {
  std::string m = e.what();
  return m.rfind("--set: ", 0) == 0 ? m.substr(7) : m;
}

// A scene value as the TOML text `--set` takes.
std::string tomlValue(const toml::node& n, const std::string& where) {
  if (auto v = n.value_exact<std::int64_t>()) return std::to_string(*v);
  if (auto v = n.value_exact<double>()) return tomlReal(*v);
  if (auto v = n.value_exact<bool>()) return *v ? "true" : "false";
  if (auto v = n.value_exact<std::string>()) {
    std::string q = "\"";
    for (char c : *v) {
      if (c == '"' || c == '\\') q += '\\';
      q += c;
    }
    return q + "\"";
  }
  throw ConfigError(where + " = " + show(n) + ": expected a number, boolean or string");
}

// [scene] keys, either quoted ("particles.count" = 300) or as subtables (particles.count = 300).
void flattenScene(const toml::table& t, const std::string& prefix, const std::string& src,
                  std::vector<std::pair<std::string, std::string>>& out) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix + std::string(k.str());
    if (const toml::table* sub = node.as_table()) {
      flattenScene(*sub, key + ".", src, out);
      continue;
    }
    out.emplace_back(key, tomlValue(node, src + ": [scene] " + key));
  }
}

std::vector<double> realList(const toml::table& c, const std::string& key, const std::string& src) {
  const std::string where = src + ": campaign." + key;
  const toml::node* n = c.get(key);
  if (!n) throw ConfigError(where + " is missing: give a list of numbers, e.g. " + key + " = [2.0, 5.0]");
  const toml::array* a = n->as_array();
  if (!a) throw ConfigError(where + " = " + show(*n) + ": expected a list of numbers, e.g. [2.0, 5.0]");
  if (a->empty()) throw ConfigError(where + " = []: the grid needs at least one value");
  std::vector<double> out;
  for (const toml::node& e : *a) {
    if (auto v = e.value_exact<double>()) out.push_back(*v);
    else if (auto i = e.value_exact<std::int64_t>()) out.push_back(static_cast<double>(*i));
    else throw ConfigError(where + ": element " + show(e) + " is not a number");
  }
  return out;
}

std::vector<std::int64_t> seedList(const toml::table& c, const std::string& src) {
  const std::string where = src + ": campaign.seeds";
  const toml::node* n = c.get("seeds");
  if (!n) throw ConfigError(where + " is missing: give a list of integers, e.g. seeds = [1, 2]");
  const toml::array* a = n->as_array();
  if (!a) throw ConfigError(where + " = " + show(*n) + ": expected a list of integers, e.g. [1, 2]");
  if (a->empty()) throw ConfigError(where + " = []: the grid needs at least one seed");
  std::vector<std::int64_t> out;
  for (const toml::node& e : *a) {
    auto v = e.value_exact<std::int64_t>();
    if (!v || *v < 0) throw ConfigError(where + ": element " + show(e) + " is not an integer >= 0");
    out.push_back(*v);
  }
  return out;
}

template <class T>
void rejectDuplicates(const std::vector<T>& v, const std::string& where) {
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (v[i] == v[j]) {
        std::ostringstream m;
        m << where << ": " << v[i] << " appears twice (each grid value names a run folder)";
        throw ConfigError(m.str());
      }
}

int intKey(const toml::table& c, const std::string& key, int def, int lo, int hi, const std::string& src,
           const std::string& meaning) {
  const toml::node* n = c.get(key);
  if (!n) return def;
  auto v = n->value_exact<std::int64_t>();
  if (!v || *v < lo || *v > hi)
    throw ConfigError(src + ": campaign." + key + " = " + show(*n) + ": must be an integer from " +
                      std::to_string(lo) + " to " + std::to_string(hi) + " (" + meaning + ")");
  return static_cast<int>(*v);
}

double realKey(const toml::table& c, const std::string& key, double def, double lo, double hi,
               const std::string& src, const std::string& meaning) {
  const toml::node* n = c.get(key);
  if (!n) return def;
  const std::optional<double> v = n->value<double>();  // integers are accepted as reals
  if (!v || !(*v >= lo && *v <= hi))
    throw ConfigError(src + ": campaign." + key + " = " + show(*n) + ": must be a number from " + tomlReal(lo) +
                      " to " + tomlReal(hi) + " (" + meaning + ")");
  return *v;
}

std::string textKey(const toml::table& c, const std::string& key, const std::string& src, bool required,
                    const std::string& def) {
  const toml::node* n = c.get(key);
  if (!n) {
    if (required) throw ConfigError(src + ": campaign." + key + " is missing (the campaign folder, e.g. \"out/campaign\")");
    return def;
  }
  auto v = n->value_exact<std::string>();
  if (!v || v->empty()) throw ConfigError(src + ": campaign." + key + " = " + show(*n) + ": expected a non-empty string");
  return *v;
}

// The grid sets these; the [scene] table must not.
const std::map<std::string, std::string>& gridKeys() {
  static const std::map<std::string, std::string> k = {
      {"particles.aspect_ratio", "campaign.aspect_ratios"},
      {"model.bond_number", "campaign.bond_numbers"},
      {"run.seed", "campaign.seeds"},
      {"run.threads", "campaign.threads_per_run"}};
  return k;
}

}  // namespace

std::string CampaignAveraging::argument() const { return automatic ? "auto" : tomlReal(seconds); }

std::vector<std::string> gridSets(double d, double bo, std::int64_t seed) {
  return {"particles.aspect_ratio=" + tomlReal(d), "model.bond_number=" + tomlReal(bo),
          "run.seed=" + std::to_string(seed)};
}

// The scene of one run, built exactly as its `rods deposit` command line builds it.
SceneConfig runScene(const CampaignSpec& c, double d, double bo, std::int64_t seed) {
  SceneConfig s;
  for (const std::string& a : gridSets(d, bo, seed)) s.set(a);
  for (const std::string& a : c.scene_sets) s.set(a);
  return s;
}

std::string runName(double d, double bo, std::int64_t seed) {
  // Appended piecewise: the one-expression form trips a false -Wrestrict of GCC 12 here.
  std::string name = "d";
  name += compactNumber(d);
  name += "_bo";
  name += compactNumber(bo);
  name += "_seed";
  name += std::to_string(seed);
  return name;
}


namespace {

// Only the tables [campaign] and [scene], and in [campaign] only its keys; returns [campaign].
const toml::table& campaignTable(const toml::table& root, const std::string& src) {
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key != "campaign" && key != "scene")
      throw ConfigError(src + ": unknown key '" + key + "': allowed are the tables [campaign] and [scene]");
    if (!node.is_table()) throw ConfigError(src + ": '" + key + "' must be a table ([" + key + "])");
  }
  const toml::table* ct = root["campaign"].as_table();
  if (!ct) throw ConfigError(src + ": the [campaign] table is missing");
  static const std::set<std::string> known = {"name", "out", "aspect_ratios", "bond_numbers",
                                              "seeds", "parallel_runs", "threads_per_run",
                                              "average_seconds"};
  for (const auto& [k, node] : *ct)
    if (!known.count(std::string(k.str())))
      throw ConfigError(src + ": unknown key 'campaign." + std::string(k.str()) +
                        "': allowed are name, out, aspect_ratios, bond_numbers, seeds, parallel_runs, threads_per_run, "
                        "average_seconds");
  return *ct;
}

// The grid's three lists, each without repeats (each grid value names a run folder).
void readGrid(const toml::table& ct, const std::string& src, CampaignSpec& c) {
  c.aspect_ratios = realList(ct, "aspect_ratios", src);
  c.bond_numbers = realList(ct, "bond_numbers", src);
  c.seeds = seedList(ct, src);
  rejectDuplicates(c.aspect_ratios, src + ": campaign.aspect_ratios");
  rejectDuplicates(c.bond_numbers, src + ": campaign.bond_numbers");
  rejectDuplicates(c.seeds, src + ": campaign.seeds");
}

// Each grid value on its own first, so that the message names the list it came from.
void checkGridValues(const CampaignSpec& c, const std::string& src) {
  for (double d : c.aspect_ratios) {
    try { SceneConfig().set("particles.aspect_ratio=" + tomlReal(d)); }
    catch (const ConfigError& e) { throw ConfigError(src + ": campaign.aspect_ratios: " + reason(e)); }
  }
  for (double bo : c.bond_numbers) {
    try { SceneConfig().set("model.bond_number=" + tomlReal(bo)); }
    catch (const ConfigError& e) { throw ConfigError(src + ": campaign.bond_numbers: " + reason(e)); }
  }
}

// campaign.average_seconds: "auto" (the default) or seconds of time averaging.
void readAveraging(const toml::table& ct, const std::string& src, CampaignAveraging& average) {
  if (const toml::node* n = ct.get("average_seconds"); n && n->is_string()) {
    if (n->value<std::string>().value() != "auto")
      throw ConfigError(src + ": campaign.average_seconds = " + show(*n) +
                        ": must be \"auto\" or a number of seconds >= 0 (time averaging of each final state "
                        "before its stress analysis; 0: none)");
  } else if (n) {
    average.automatic = false;
    average.seconds = realKey(ct, "average_seconds", 0.0, 0.0, kMaxRequestedAveragingSeconds, src,
                              "\"auto\" or seconds of time averaging of each final state before its "
                              "stress analysis; 0: none");
  }
}

// [scene] as `--set` arguments, each checked alone; the grid's own keys are refused.
std::vector<std::string> sceneSets(const toml::table& root, const std::string& src) {
  std::vector<std::string> sets;
  const toml::table* st = root["scene"].as_table();
  if (!st) return sets;
  std::vector<std::pair<std::string, std::string>> keys;
  flattenScene(*st, "", src, keys);
  for (const auto& [key, value] : keys) {
    const auto g = gridKeys().find(key);
    if (g != gridKeys().end())
      throw ConfigError(src + ": [scene] " + key + ": set by " + g->second + ", not in [scene]");
    const std::string a = key + "=" + value;
    try { SceneConfig().set(a); }
    catch (const ConfigError& e) { throw ConfigError(src + ": [scene] " + reason(e)); }
    sets.push_back(a);
  }
  return sets;
}

// Cross-key checks (a box narrower than a rod, ...) for every point of the grid, and a folder
// name of its own for every run.
void checkGridPoints(const CampaignSpec& c, const std::string& src) {
  std::set<std::string> names;
  for (double d : c.aspect_ratios)
    for (double bo : c.bond_numbers) {
      try { runScene(c, d, bo, c.seeds.front()); }
      catch (const ConfigError& e) {
        throw ConfigError(src + ": the run with d = " + compactNumber(d) + ", Bo = " + compactNumber(bo) + ": " + reason(e));
      }
      for (std::int64_t s : c.seeds)
        if (!names.insert(runName(d, bo, s)).second)
          throw ConfigError(src + ": two grid points share the folder name " + runName(d, bo, s) +
                            " (values too close); make them differ in the first 10 digits");
    }
}

}  // namespace

CampaignSpec parseCampaign(const std::string& text, const std::string& src) {
  const toml::table root = parseToml(text, src);
  const toml::table& ct = campaignTable(root, src);
  CampaignSpec c;
  c.source = src;
  c.out = textKey(ct, "out", src, true, "");
  c.name = textKey(ct, "name", src, false, fs::path(src).stem().string());
  readGrid(ct, src, c);
  c.parallel_runs = intKey(ct, "parallel_runs", 1, 1, 256, src, "runs at once, each a separate process");
  c.threads_per_run = intKey(ct, "threads_per_run", 1, 0, 4096, src, "worker threads of each run; 0: all cores");
  readAveraging(ct, src, c.average);
  checkGridValues(c, src);
  c.scene_sets = sceneSets(root, src);
  checkGridPoints(c, src);
  return c;
}

CampaignSpec loadCampaign(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read campaign file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseCampaign(ss.str(), path);
}

}  // namespace rods
