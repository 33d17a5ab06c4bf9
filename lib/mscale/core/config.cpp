#include "mscale/core/config.h"

#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "mscale/core/error.h"

namespace mscale {

struct Config::Impl {
  toml::table table;
  std::string path;
  std::map<std::string, size_t> lines;  // each key's line, for messages (the copy has none)
  /// "FILE: line N: 'key' must be ...".
  [[noreturn]] void wrongType(const std::string& key, const std::string& must) const {
    const auto it = lines.find(key);
    throw InputError(path, (it != lines.end() ? "line " + std::to_string(it->second) + ": " : std::string()) + "'" + key +
                               "' must be " + must);
  }
};

namespace {
/// The text handed to toml++, made ASCII. toml++ 3.3.0 (Debian 12's) reaches
/// __builtin_unreachable() on some non-ASCII code points where it tests for whitespace, e.g.
/// U+00A7 after a line-ending backslash (tomlplusplus issues #190 and #295, fixed upstream by
/// PR #305): undefined behaviour on a hostile file, found by tests/fuzz/fuzz_config. Every key
/// and value of mscale's tables is ASCII, so non-ASCII bytes in comments become spaces (lines
/// and columns keep their numbers) and one anywhere else is refused, naming its line.
std::string asciiForToml(std::string text, const std::string& path) {
  enum class In { Code, Comment, Basic, Literal, MultiBasic, MultiLiteral } in = In::Code;
  size_t line = 1;
  auto triple = [&](size_t i, char q) { return text.compare(i, 3, std::string(3, q)) == 0; };
  // An escape skips the next character unless it is a line end or non-ASCII (checked next).
  auto escapes = [&](size_t i) { return i + 1 < text.size() && text[i + 1] != '\n' && static_cast<unsigned char>(text[i + 1]) < 0x80; };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      if (in != In::MultiBasic && in != In::MultiLiteral) in = In::Code;  // an open string is toml++'s error
      continue;
    }
    if (static_cast<unsigned char>(c) >= 0x80) {
      if (in != In::Comment)
        throw InputError(path, "line " + std::to_string(line) +
                                   ": a non-ASCII character outside a comment (mscale's configuration keys and values are ASCII)");
      text[i] = ' ';
      continue;
    }
    if (in == In::Code) {
      if (c == '#') in = In::Comment;
      if (c == '"') in = triple(i, '"') ? In::MultiBasic : In::Basic;
      if (c == '\'') in = triple(i, '\'') ? In::MultiLiteral : In::Literal;
      if (in == In::MultiBasic || in == In::MultiLiteral) i += 2;
    } else if (in == In::Basic || in == In::MultiBasic || in == In::Literal || in == In::MultiLiteral) {
      const bool multi = in == In::MultiBasic || in == In::MultiLiteral;
      const char quote = in == In::Basic || in == In::MultiBasic ? '"' : '\'';
      if (quote == '"' && c == '\\' && escapes(i)) {
        ++i;
      } else if (c == quote && (!multi || triple(i, quote))) {
        if (multi) i += 2;
        in = In::Code;
      }
    }
  }
  return text;
}
}  // namespace

Config::Config() : impl_(new Impl) {}
Config::~Config() = default;
Config::Config(Config&&) noexcept = default;
Config& Config::operator=(Config&&) noexcept = default;

Config Config::load(const std::string& path, const std::string& table, const std::string& known) {
  Config c;
  c.impl_->path = path;
  toml::table all;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder, not a TOML configuration file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the configuration");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string ascii = asciiForToml(text.str(), path);
  try {
    all = toml::parse(ascii, path);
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
  for (const auto& [k, v] : *t) {  // the parsed table: a copy has no source lines
    c.impl_->lines[std::string(k.str())] = v.source().begin.line;
    if (list.find("," + std::string(k.str()) + ",") == std::string::npos)
      throw InputError(path, "line " + std::to_string(v.source().begin.line) + ": [" + table + "] has an unknown key '" +
                                 std::string(k.str()) + "' (known: " + known + ")");
  }
  return c;
}

void Config::refuse(const std::string& key, const std::string& problem) const {
  const auto it = impl_->lines.find(key);
  throw InputError(impl_->path, (it != impl_->lines.end() ? "line " + std::to_string(it->second) + ": " : std::string()) +
                                    "'" + key + "': " + problem);
}

std::optional<double> Config::number(const std::string& key) const {
  const auto node = impl_->table[key];
  if (!node) return std::nullopt;
  if (node.is_number()) return node.value<double>();
  impl_->wrongType(key, "a number");
}

std::optional<bool> Config::boolean(const std::string& key) const {
  const auto node = impl_->table[key];
  if (!node) return std::nullopt;
  // value<bool>() would take 12 as true: only a TOML boolean is one.
  if (node.is_boolean()) return node.value<bool>();
  impl_->wrongType(key, "true or false");
}

std::optional<std::string> Config::text(const std::string& key) const {
  const auto node = impl_->table[key];
  if (!node) return std::nullopt;
  if (node.is_string()) return node.value<std::string>();
  impl_->wrongType(key, "a string");
}

std::optional<std::vector<double>> Config::numbers(const std::string& key) const {
  const auto node = impl_->table[key];
  if (!node) return std::nullopt;
  std::vector<double> out;
  if (const toml::array* a = node.as_array())
    for (const auto& v : *a) {
      if (!v.is_number()) {
        out.clear();
        break;
      }
      out.push_back(*v.value<double>());
    }
  if (out.empty()) impl_->wrongType(key, "an array of numbers, such as [0.03, 0.1]");
  return out;
}

}  // namespace mscale
