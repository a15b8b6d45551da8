#pragma once
// TOML text to a toml++ table, a syntax error becoming a ConfigError "SOURCE:LINE:COLUMN: TOML
// syntax error: ..." (scene and campaign files report it alike).
#include <toml++/toml.h>

#include <sstream>
#include <string>

#include "scene_config.hpp"

namespace rods {

inline toml::table parseToml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": TOML syntax error: " << e.description();
    throw ConfigError(msg.str());
  }
}

}  // namespace rods
