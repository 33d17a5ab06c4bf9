#include "options.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <malloc.h>

#include "mscale/core/error.h"

namespace mscale::cli {

Options::Options(std::string command, std::string synopsis, std::string description)
    : command_(std::move(command)), synopsis_(std::move(synopsis)), description_(std::move(description)) {
  flag("help", "show this help and exit");
}

Options& Options::value(const std::string& n, const std::string& m, const std::string& h, const std::string& d) {
  specs_.push_back({n, m, h, d, false});
  return *this;
}

Options& Options::flag(const std::string& n, const std::string& h) {
  specs_.push_back({n, "", h, "", true});
  return *this;
}

Options& Options::positional(const std::string& n, const std::string& h, bool optional) {
  positionals_.emplace_back(n, h);
  positionalOptional_.push_back(optional);
  return *this;
}

Options& Options::engineFlags() {
  value("threads", "N", "worker threads (default: all cores)");
  value("memory", "SIZE", "memory budget, e.g. 512M or 2G", "1G");
  value("config", "FILE", "TOML configuration (flags override it)");
  value("tile-points", "N", "points per tile (default: derived from --memory)");
  flag("quiet", "no progress output");
  flag("resume", "continue an interrupted run from its journal");
  return *this;
}

void Options::printHelp() const {
  std::printf("usage: mscale %s %s\n\n%s\n\n", command_.c_str(), synopsis_.c_str(), description_.c_str());
  if (!positionals_.empty()) {
    std::printf("arguments:\n");
    for (const auto& p : positionals_) std::printf("  %-22s %s\n", p.first.c_str(), p.second.c_str());
    std::printf("\n");
  }
  std::printf("options:\n");
  for (const auto& s : specs_) {
    std::string left = "--" + s.name + (s.isFlag ? "" : " " + s.metavar);
    std::string help = s.help + (s.dflt.empty() ? "" : " (default " + s.dflt + ")");
    std::printf("  %-22s %s\n", left.c_str(), help.c_str());
  }
}

bool Options::parse(int argc, char** argv) {
  commandLine_ = "mscale " + command_;
  for (int i = 0; i < argc; ++i) commandLine_ += std::string(" ") + argv[i];
  size_t pos = 0;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit((unsigned char)a[1]) || a[1] == '.'))) {
      std::string name = a.substr(a[1] == '-' ? 2 : 1), val;
      bool inlineVal = false;
      const size_t eq = name.find('=');
      if (eq != std::string::npos) {
        val = name.substr(eq + 1);
        name = name.substr(0, eq);
        inlineVal = true;
      }
      if (name == "o") name = "output";
      if (name == "n") name = "points";
      if (name == "h") name = "help";
      const Spec* spec = nullptr;
      for (const auto& s : specs_)
        if (s.name == name) spec = &s;
      if (!spec) throw UsageError("mscale " + command_ + ": unknown option '" + a + "' (see --help)");
      if (spec->isFlag) {
        if (inlineVal) throw UsageError("mscale " + command_ + ": --" + name + " takes no value");
        values_[name] = "1";
        given_[name] = true;
      } else {
        if (!inlineVal) {
          if (i + 1 >= argc) throw UsageError("mscale " + command_ + ": --" + name + " needs a value (" + spec->metavar + ")");
          val = argv[++i];
        }
        values_[name] = val;
        given_[name] = true;
      }
      continue;
    }
    if (pos >= positionals_.size()) throw UsageError("mscale " + command_ + ": unexpected argument '" + a + "'");
    values_[positionals_[pos++].first] = a;
  }
  if (has("help")) {
    printHelp();
    return false;
  }
  for (size_t p = pos; p < positionals_.size(); ++p)
    if (!positionalOptional_[p])
      throw UsageError("mscale " + command_ + ": missing argument " + positionals_[p].first + " (see --help)");
  for (const auto& s : specs_)
    if (!s.isFlag && !s.dflt.empty() && !values_.count(s.name)) values_[s.name] = s.dflt;
  return true;
}

bool Options::has(const std::string& n) const { return values_.count(n) > 0; }

std::string Options::get(const std::string& n) const {
  auto it = values_.find(n);
  return it == values_.end() ? std::string() : it->second;
}

double Options::getDouble(const std::string& n) const {
  const std::string v = get(n);
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(d)) throw UsageError("--" + n + ": '" + v + "' is not a number");
  return d;
}

long long Options::getInt(const std::string& n) const {
  const std::string v = get(n);
  char* end = nullptr;
  const long long d = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0') throw UsageError("--" + n + ": '" + v + "' is not an integer");
  return d;
}

std::vector<double> Options::getPositiveList(const std::string& name) const {
  const std::string list = get(name);
  std::vector<double> out;
  for (size_t a = 0; a <= list.size();) {
    size_t b = list.find(',', a);
    if (b == std::string::npos) b = list.size();
    const std::string item = list.substr(a, b - a);
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !(x > 0) || !std::isfinite(x))
      throw UsageError("--" + name + ": '" + item + "' is not a positive number");
    out.push_back(x);
    a = b + 1;
  }
  return out;
}

void keepLargeAllocations() {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

void requireExtension(const std::string& option, const std::string& path, const std::string& extension,
                      const std::string& format) {
  std::string tail = path.size() >= extension.size() ? path.substr(path.size() - extension.size()) : "";
  for (auto& c : tail) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (tail != extension)
    throw UsageError(option + " " + path + ": this writes " + format + "; give a name ending in " + extension);
}

OutputClaim claimOutputs(const std::vector<std::pair<std::string, std::string>>& outputs,
                         const std::vector<std::string>& inputs) {
  for (const auto& out : outputs) {
    io::checkWritable(out.second);
    io::refuseInputAsOutput(out.first, out.second, inputs);
  }
  OutputClaim claim;
  for (const auto& out : outputs) claim.locks.push_back(std::make_unique<io::OutputLock>(out.second));
  return claim;
}

std::string regionFile(const std::string& roi) {
  if (roi.rfind("ids:", 0) == 0 || roi.rfind("ply:", 0) == 0) return roi.substr(4);
  return "";
}

}  // namespace mscale::cli
