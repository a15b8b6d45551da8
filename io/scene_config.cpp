#include "scene_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "toml_parse.hpp"

namespace rods {

namespace {

using I = std::int64_t;

std::vector<ParamSpec> makeTable() {
  const double inf = 1e300;
  return {
      {"particles.count", I{6000}, "number of rods to deposit", 1, 16000000},
      {"particles.aspect_ratio", 5.0, "d = length / width (1: disks)", 1.0, 1000},
      {"model.bond_number", 0.0, "Bo = F_c / (m g), m the particle mass", 0, inf},
      {"model.friction", 0.5, "Coulomb coefficient mu (0: frictionless)", 0, 100},
      {"model.k_n", 1e3, "Hertz stiffness: F = k_n delta^{3/2}", 0, inf, true},
      {"model.k_t", 1e2, "tangential spring (linear), paper: 0.1 k_n", 0, inf},
      {"model.gamma_n", 3e2, "normal damping rate (1/s), multiplies m_eff", 0, inf},
      {"model.gamma_t", 1e2, "tangential damping rate (1/s)", 0, inf},
      {"model.cohesion_range", 1e-4, "d_c: attraction while the gap is below d_c (widths)", 0, 1},
      {"model.density", 1e-6, "areal density rho", 0, inf, true},
      {"model.gravity", 10.0, "g", 0, inf, true},
      {"integration.dt", 5e-6, "time step (s)", 0, 1, true},
      {"integration.integrator", std::string("gear"), "gear (5th-order Gear) or verlet", 0, 0, false, {"gear", "verlet"}},
      {"box.width", 0.0, "inner width in widths; 0: 20 d (the paper's)", 0, inf},
      {"box.height", 0.0, "wall height in widths; 0: room for the deposit and the feed", 0, inf},
      {"feed.mode", std::string("drop"),
       "drop: insert drop_height above the deposit; fixed: insert at insert_height", 0, 0, false, {"drop", "fixed"}},
      {"feed.drop_height", 2.0, "drop mode: height above the deposit top, in rod lengths", 0, inf, true},
      {"feed.insert_height", 0.0, "fixed mode: insertion height in widths; 0: top of the box", 0, inf},
      {"feed.rate", 200.0, "rods inserted per simulated second", 0, inf, true},
      {"feed.max_speed", 0.5, "initial speed uniform in [0, max_speed], random direction", 0, inf},
      {"feed.max_spin", 2.0, "initial angular velocity uniform in [-max_spin, max_spin]", 0, inf},
      {"stop.ke_orders", 4.0, "relax until KE/rod fell this many decades below its peak after the last rod landed", 0, 30, true},
      {"stop.max_relax_time", 5.0, "cap on the relaxation after the last rod landed (s)", 0, inf, true},
      {"stop.feed_stall_time", 0.0,
       "end the run (not settled) when no rod could be inserted for this long (s); 0: twice the fall from the "
       "insertion height plus 1 s",
       0, inf},
      {"stop.max_overlap", 0.05, "stop with a diagnostic when an overlap exceeds this (widths)", 0, 1, true},
      {"stop.max_steps", I{0}, "stop after this many time steps in all (0: no limit)", 0, 9.2e18},
      {"checkpoint.every_minutes", 10.0, "wall-clock minutes between checkpoints (0: none by time)", 0, inf},
      {"checkpoint.every_steps", I{0}, "time steps between checkpoints (0: none by count)", 0, 9.2e18},
      {"checkpoint.keep", I{3}, "newest checkpoints kept in OUT/checkpoints (older ones are deleted)", 1, 1000},
      {"output.snapshot_interval", 0.5, "simulated seconds between snapshots", 0, inf, true},
      {"output.series_interval", 0.01, "simulated seconds between time-series rows", 0, inf, true},
      {"output.progress_interval", 2.0, "wall seconds between progress lines", 0, inf, true},
      {"output.picture", true, "write an SVG picture of the final packing"},
      {"output.in_situ", false, "in-situ measurements by the step graph's analysis node: /series columns "
                                "coordination (neighbours per rod) and kinetic_rotational (per rod)"},
      {"run.seed", I{1}, "random seed of the feed", 0, 9.2e18},
      {"run.threads", I{0}, "worker threads; 0: all cores, in fewer bands while the scene is small (under 700 rods a band)", 0, 4096},
  };
}

std::string typeName(const ConfigValue& v) {
  switch (v.index()) {
    case 0: return "integer";
    case 1: return "number";
    case 2: return "boolean";
    default: return "string";
  }
}

std::string show(const ConfigValue& v) {
  std::ostringstream s;
  s.precision(10);
  std::visit([&](const auto& x) {
    using T = std::decay_t<decltype(x)>;
    if constexpr (std::is_same_v<T, std::string>) s << '"' << x << '"';
    else if constexpr (std::is_same_v<T, bool>) s << (x ? "true" : "false");
    else if constexpr (std::is_same_v<T, double>) {
      s << x;
      if (std::isfinite(x) && s.str().find_first_of(".eEn") == std::string::npos) s << ".0";
    } else s << x;
  }, v);
  return s.str();
}

const ParamSpec* findSpec(const std::string& key) {
  for (const ParamSpec& p : sceneParameters())
    if (p.key == key) return &p;
  return nullptr;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

// Converts a parsed TOML node to the parameter's type (integers are accepted for numbers).
ConfigValue convert(const toml::node& node, const ParamSpec& spec, const std::string& where) {
  auto fail = [&](const std::string& got) {
    return ConfigError(where + ": " + spec.key + " = " + got + ": expected " +
                       typeName(spec.default_value) + " (" + spec.help + ")");
  };
  std::ostringstream raw;
  node.visit([&](const auto& v) { raw << v; });
  switch (spec.default_value.index()) {
    case 0:
      if (auto v = node.value_exact<std::int64_t>()) return *v;
      throw fail(raw.str());
    case 1:
      if (auto v = node.value_exact<double>()) return *v;
      if (auto v = node.value_exact<std::int64_t>()) return static_cast<double>(*v);
      throw fail(raw.str());
    case 2:
      if (auto v = node.value_exact<bool>()) return *v;
      throw fail(raw.str());
    default:
      if (auto v = node.value_exact<std::string>()) return *v;
      throw fail(raw.str());
  }
}

}  // namespace

const std::vector<ParamSpec>& sceneParameters() {
  static const std::vector<ParamSpec> table = makeTable();
  return table;
}

std::string closestKey(const std::string& key) {
  std::string best;
  std::size_t best_d = 1000;
  for (const ParamSpec& p : sceneParameters()) {
    // Compare both the full dotted key and its last part (a key put in the wrong section).
    const std::string tail = p.key.substr(p.key.find('.') + 1);
    const std::string key_tail = key.substr(key.find('.') == std::string::npos ? 0 : key.find('.') + 1);
    const std::size_t d = std::min(editDistance(key, p.key), editDistance(key_tail, tail) + 1);
    if (d < best_d) {
      best_d = d;
      best = p.key;
    }
  }
  return best_d <= std::max<std::size_t>(3, key.size() / 3) ? best : std::string();
}

SceneConfig::SceneConfig() {
  for (const ParamSpec& p : sceneParameters()) values_[p.key] = p.default_value;
}

void SceneConfig::assign(const std::string& key, const ConfigValue& v, const std::string& where) {
  const ParamSpec* spec = findSpec(key);
  if (!spec) {
    const std::string hint = closestKey(key);
    throw ConfigError(where + ": unknown key '" + key + "'" +
                      (hint.empty() ? "" : "; did you mean '" + hint + "'?") +
                      " (rods deposit --print-defaults lists every key)");
  }
  const std::string shown = key + " = " + show(v);
  if (v.index() == 1 || v.index() == 0) {
    const double x = v.index() == 1 ? std::get<double>(v) : static_cast<double>(std::get<I>(v));
    if (!std::isfinite(x)) throw ConfigError(where + ": " + shown + ": must be a finite number");
    const bool low = spec->min_exclusive ? !(x > spec->min) : !(x >= spec->min);
    if (low || x > spec->max) {
      std::ostringstream range;
      range << (spec->min_exclusive ? "> " : ">= ") << spec->min;
      if (spec->max < 1e299) range << " and <= " << spec->max;
      throw ConfigError(where + ": " + shown + ": must be " + range.str() + " (" + spec->help + ")");
    }
  }
  if (v.index() == 3 && !spec->choices.empty()) {
    const std::string& s = std::get<std::string>(v);
    if (std::find(spec->choices.begin(), spec->choices.end(), s) == spec->choices.end()) {
      std::string allowed;
      for (const std::string& c : spec->choices) allowed += (allowed.empty() ? "" : ", ") + c;
      throw ConfigError(where + ": " + shown + ": allowed values are " + allowed);
    }
  }
  values_[key] = v;
}

SceneConfig SceneConfig::fromString(const std::string& text, const std::string& where) {
  SceneConfig c;
  const toml::table root = parseToml(text, where);
  for (const auto& [section, node] : root) {
    const std::string s(section.str());
    const toml::table* t = node.as_table();
    if (!t) {
      const std::string hint = closestKey(s);
      throw ConfigError(where + ": '" + s + "' must be inside a [section]" +
                        (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
    }
    for (const auto& [name, value] : *t) {
      const std::string key = s + "." + std::string(name.str());
      const ParamSpec* spec = findSpec(key);
      if (!spec) c.assign(key, ConfigValue{}, where);  // throws with a suggestion
      c.assign(key, convert(value, *spec, where), where);
    }
  }
  c.validate();
  return c;
}

SceneConfig SceneConfig::fromFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty()) throw ConfigError("scene file '': an empty name (omit it to run the defaults)");
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw ConfigError("scene file '" + path + "': no such file");
  if (!fs::is_regular_file(st))
    throw ConfigError("scene file '" + path + "': not a regular file (" +
                      (fs::is_directory(st) ? std::string("a folder") : std::string("a device, pipe or socket")) +
                      "); give a TOML file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxSceneFileBytes)
    throw ConfigError("scene file '" + path + "': " + std::to_string(size) + " bytes, more than the " +
                      std::to_string(kMaxSceneFileBytes) + " a scene file may have");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("cannot read scene file '" + path + "'");
  std::string text(kMaxSceneFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxSceneFileBytes)  // grew while being read
    throw ConfigError("scene file '" + path + "': more than the " + std::to_string(kMaxSceneFileBytes) +
                      " bytes a scene file may have");
  return fromString(text, path);
}

void SceneConfig::set(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set '" + assignment + "': expected section.key=value");
  std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  key.erase(key.find_last_not_of(' ') + 1);
  const ParamSpec* spec = findSpec(key);
  if (!spec) assign(key, ConfigValue{}, "--set");  // throws with a suggestion
  toml::table t;
  try {
    t = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    t = toml::table{{"v", value}};  // a bare word: take it as a string
  }
  assign(key, convert(*t.get("v"), *spec, "--set"), "--set");
  validate();
}

double SceneConfig::real(const std::string& key) const { return std::get<double>(values_.at(key)); }
std::int64_t SceneConfig::integer(const std::string& key) const { return std::get<I>(values_.at(key)); }
bool SceneConfig::flag(const std::string& key) const { return std::get<bool>(values_.at(key)); }
const std::string& SceneConfig::text(const std::string& key) const {
  return std::get<std::string>(values_.at(key));
}

void SceneConfig::validate() const {
  const double d = real("particles.aspect_ratio");
  const double width = real("box.width");
  if (width > 0 && width < d + 0.01) {
    std::ostringstream m;
    m << "box.width = " << width << " is too narrow for a rod of length d = " << d << ": must be at least d + 0.01 = "
      << d + 0.01 << " (0 picks 20 d)";
    throw ConfigError(m.str());
  }
  if (text("feed.mode") == "fixed" && real("box.height") > 0 && real("feed.insert_height") > real("box.height")) {
    throw ConfigError("feed.insert_height = " + show(values_.at("feed.insert_height")) +
                      " is above box.height = " + show(values_.at("box.height")));
  }
}

bool changeableOnResume(const std::string& key) {
  if (key == "output.in_situ") return false;  // it decides which /series columns exist
  const std::string section = key.substr(0, key.find('.'));
  return section == "output" || section == "stop" || section == "checkpoint" || key == "run.threads";
}

std::vector<std::string> fixedKeyDifferences(const SceneConfig& before, const SceneConfig& after) {
  std::vector<std::string> out;
  for (const ParamSpec& p : sceneParameters()) {
    const ConfigValue& a = before.values().at(p.key);
    const ConfigValue& b = after.values().at(p.key);
    if (!changeableOnResume(p.key) && a != b) out.push_back(p.key + ": " + show(a) + " -> " + show(b));
  }
  return out;
}

std::string SceneConfig::toToml() const {
  std::ostringstream out;
  std::string section;
  for (const ParamSpec& p : sceneParameters()) {
    const std::string s = p.key.substr(0, p.key.find('.'));
    if (s != section) {
      out << (section.empty() ? "" : "\n") << "[" << s << "]\n";
      section = s;
    }
    out << p.key.substr(s.size() + 1) << " = " << show(values_.at(p.key)) << "\n";
  }
  return out.str();
}

std::string annotatedDefaults() {
  std::ostringstream out;
  out << "# rods deposition scene: every key with its default (units: rod width w = 1, s, m/s).\n"
         "# Values outside the allowed range are rejected with a message naming the key.\n";
  std::string section;
  for (const ParamSpec& p : sceneParameters()) {
    const std::string s = p.key.substr(0, p.key.find('.'));
    if (s != section) {
      out << "\n[" << s << "]\n";
      section = s;
    }
    out << "# " << p.help;
    if (!p.choices.empty()) {
      out << " (one of:";
      for (const std::string& c : p.choices) out << " " << c;
      out << ")";
    }
    out << "\n" << p.key.substr(s.size() + 1) << " = " << show(p.default_value) << "\n";
  }
  return out.str();
}

}  // namespace rods
