#pragma once
// Scene files (TOML): every parameter of a deposition run, described once in a table that drives
// parsing, validation (type, range, allowed values, did-you-mean for unknown keys), --set
// overrides, the annotated defaults (`rods deposit --print-defaults`) and the copy stored in the
// run's output file.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace rods {

// A bad scene: the message names the file, the key, the value and what is allowed.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using ConfigValue = std::variant<std::int64_t, double, bool, std::string>;

struct ParamSpec {
  std::string key;  // dotted: "section.name"
  ConfigValue default_value;
  std::string help;
  double min = -1e300, max = 1e300;  // bounds for numbers (max inclusive)
  bool min_exclusive = false;        // min itself not allowed
  std::vector<std::string> choices;  // allowed strings (empty: any)

  ParamSpec(std::string k, ConfigValue def, std::string h, double lo = -1e300, double hi = 1e300,
            bool lo_excl = false, std::vector<std::string> allowed = {})
      : key(std::move(k)), default_value(std::move(def)), help(std::move(h)), min(lo), max(hi),
        min_exclusive(lo_excl), choices(std::move(allowed)) {}
};

// The table of every scene parameter, in the order of the annotated defaults.
const std::vector<ParamSpec>& sceneParameters();

// Scene files are small text: a larger file (or a device) is refused before it is read.
inline constexpr std::size_t kMaxSceneFileBytes = 1 << 20;

class SceneConfig {
 public:
  SceneConfig();  // all defaults
  // Reads a TOML file (a regular file of at most kMaxSceneFileBytes); unknown keys, wrong types and out-of-range values throw ConfigError.
  static SceneConfig fromFile(const std::string& path);
  static SceneConfig fromString(const std::string& toml_text, const std::string& source_name);
  // Applies "section.key=value" (the value in TOML syntax; bare words are taken as strings).
  void set(const std::string& assignment);

  double real(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool flag(const std::string& key) const;
  const std::string& text(const std::string& key) const;

  // Cross-parameter checks (box narrower than a rod, ...); throws ConfigError.
  void validate() const;
  // The effective configuration as TOML, every key present (stored in the run file).
  std::string toToml() const;
  const std::map<std::string, ConfigValue>& values() const { return values_; }

 private:
  void assign(const std::string& key, const ConfigValue& v, const std::string& source);
  std::map<std::string, ConfigValue> values_;
};

// Keys a resumed run may change: output, stopping and checkpoint settings and the thread count.
// Everything else (model, particles, box, feed, integration, seed) defines the physics.
bool changeableOnResume(const std::string& key);
// "key: old -> new" for every physics key that differs.
std::vector<std::string> fixedKeyDifferences(const SceneConfig& before, const SceneConfig& after);

// The annotated complete defaults file.
std::string annotatedDefaults();

// Closest known key to `key` by edit distance (empty if nothing is close).
std::string closestKey(const std::string& key);

}  // namespace rods
