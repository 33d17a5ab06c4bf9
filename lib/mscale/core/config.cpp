#include "mscale/core/config.h"

#include <toml++/toml.h>

#include <sstream>

#include "mscale/core/error.h"

namespace mscale {

struct Config::Impl {
  toml::table table;
  std::string path;
};

Config::Config() : impl_(new Impl) {}
Config::~Config() = default;
Config::Config(Config&&) noexcept = default;
Config& Config::operator=(Config&&) noexcept = default;

Config Config::load(const std::string& path, const std::string& table, const std::string& known) {
  Config c;
  c.impl_->path = path;
  toml::table all;
  try {
    all = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << "line " << e.source().begin.line << ": " << e.description();
    throw InputError(path, msg.str());
  }
  // A file without the subcommand's table sets nothing for it: most likely another
  // subcommand's file (salient.toml given to analyze) or a misspelt table. Refused, as an
  // unknown key is, rather than run on the defaults the user meant to change.
  const toml::table* t = all[table].as_table();
  if (!t) {
    std::string present;
    for (const auto& [k, v] : all)
      if (v.is_table()) present += (present.empty() ? "" : ", ") + std::string("[") + std::string(k.str()) + "]";
    throw InputError(path, "no [" + table + "] table, so it sets nothing for `mscale " + table + "`" +
                               (present.empty() ? std::string() : " (its tables: " + present + ")") +
                               "; configs/" + table + ".toml lists every key of [" + table + "]");
  }
  c.impl_->table = *t;
  const std::string list = "," + known + ",";
  for (const auto& [k, v] : c.impl_->table) {
    if (list.find("," + std::string(k.str()) + ",") == std::string::npos)
      throw InputError(path, "[" + table + "] has an unknown key '" + std::string(k.str()) + "' (known: " + known + ")");
  }
  return c;
}

std::optional<double> Config::number(const std::string& key) const {
  const auto node = impl_->table[key];
  if (!node) return std::nullopt;
  if (auto v = node.value<double>()) return *v;
  throw InputError(impl_->path, "'" + key + "' must be a number");
}

std::optional<bool> Config::boolean(const std::string& key) const {
  const auto node = impl_->table[key];
  if (!node) return std::nullopt;
  if (auto v = node.value<bool>()) return *v;
  throw InputError(impl_->path, "'" + key + "' must be true or false");
}

std::optional<std::string> Config::text(const std::string& key) const {
  const auto node = impl_->table[key];
  if (!node) return std::nullopt;
  if (auto v = node.value<std::string>()) return *v;
  throw InputError(impl_->path, "'" + key + "' must be a string");
}

}  // namespace mscale
