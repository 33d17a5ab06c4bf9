// mscale view FILE.h5 [--port 0] [--host 127.0.0.1] [--open] [--budget 2M] [-o OUT.ply]: the
// equalizer of seed 002 §5 as a local web page (lib/mscale/view). Parses, starts, reports.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "commands.h"
#include "mscale/core/config.h"
#include "mscale/core/error.h"
#include "mscale/core/param_text.h"
#include "mscale/view/server.h"
#include "cli_context.h"
#include "command_line.h"
#include "mscale/io/scan_writer.h"
#include "output_claim.h"

namespace mscale::cli {

namespace {
/// "2M", "500k", "1000000": a point count (k and M are powers of 1000: points, not bytes).
size_t parsePointCount(const std::string& text) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string unit = used ? text.substr(used) : "";
  const double scale = unit.empty() ? 1 : unit == "k" || unit == "K" ? 1e3 : unit == "M" || unit == "m" ? 1e6 : 0;
  if (used == 0 || scale == 0 || !(v * scale >= 1) || v * scale > 4e9)
    throw UsageError("--budget: '" + text + "' is not a point count (e.g. 2M, 500k, 100000)");
  return size_t(v * scale);
}
}  // namespace

CommandLine viewCommandLine() {
  CommandLine o("view", "FILE.h5 [--port P] [--host H] [--open] [--budget N] [-o OUT.ply]",
            "Serves the equalizer of seed 002 §5 for one `mscale analyze` output as a local web page: the\n"
            "points drawn with WebGL2, one slider per band (gain 0..3) of the pertinent scales of the whole\n"
            "cloud or of a picked region (click a point for a sphere, shift-drag for a box), local edits with\n"
            "a falloff, several edits one after another (their changes summed: P = P^L + sum_e (P_e - P^L)),\n"
            "undo and reset. The gains are applied on the GPU: a slider move redraws, it reads nothing.\n"
            "Save writes the edited points as `mscale edit` writes them (the same bytes for one edit, but the\n"
            "header comments) to -o, or to FILE.edited.ply beside the input (FILE.edited-2.ply, ... when it\n"
            "exists); no request names a path.\n"
            "The first line on stdout is `URL: http://HOST:PORT/?token=TOKEN`: the token (128 random bits,\n"
            "new each run) is needed by every call, and the server answers only to a Host header of\n"
            "HOST:PORT, localhost:PORT or an IP address with :PORT (a page whose own name was made to\n"
            "point here is refused). A port in use or a host that is not this machine's exits 2.\n"
            "Ctrl-C stops it.");
  o.positional("FILE", "an `mscale analyze` output")
      .value("port", "P", "TCP port (0: a free one)", "0")
      .value("host", "H", "address to bind (another than loopback exposes the page to the network)", "127.0.0.1")
      .value("budget", "N", "points drawn at most; above, every ceil(N_points/N)-th point is shown (saves edit all)", "2M")
      .value("output", "OUT.ply", "where Save writes (-o; default FILE.edited.ply beside the input, numbered)")
      .flag("open", "open the page in the default browser (xdg-open)")
      .flag("quiet", "print only the URL line")
      .configFlag("view");
  return o;
}

int cmdView(int argc, char** argv) {
  CommandLine o = viewCommandLine();
  if (!o.parse(argc, argv)) return 0;
  view::ServerOptions s;
  // A flag the user gave, else the --config file's [view] table (port, host, budget), else the default.
  const Config cfg = o.has("config") ? Config::load(o.get("config"), "view", "port,host,budget") : Config();
  s.host = o.given("host") ? o.get("host") : cfg.text("host").value_or(o.get("host"));
  const long long port =
      o.given("port") ? o.getInt("port")
      : cfg.number("port")
          ? cfg.checked("port", [&] { return wholeNumberIn(*cfg.number("port"), 0, 65535, "--port must be in [0, 65535]"); })
          : o.getInt("port");
  if (port < 0 || port > 65535) throw UsageError("--port must be in [0, 65535]");
  s.port = int(port);
  s.session.budget = parsePointCount(o.given("budget") ? o.get("budget") : cfg.text("budget").value_or(o.get("budget")));
  std::vector<std::pair<std::string, std::string>> outputs;
  if (o.has("output")) {
    io::requireExtension("-o", o.get("output"), ".ply", "PLY");
    outputs.emplace_back("-o", o.get("output"));
    s.session.output = o.get("output");
  }
  // Writable, not the input, and locked against a second server on it, for the server's life:
  // each save replaces the file under a temporary name.
  const auto claim = claimOutputs(outputs, {o.get("FILE")});
  refuseTheScanOfTheStore(outputs, o.get("FILE"));
  s.session.command = o.commandLine();
  const CliContext context(0, o.on("quiet"));
  view::Server server(context, o.get("FILE"), s);
  std::printf("URL: %s\n", server.url().c_str());
  std::fflush(stdout);
  if (!o.on("quiet")) {
    const auto& a = server.session().analysis();
    std::fprintf(stderr, "view: %s, %zu points (%zu shown), %zu levels; saves go to %s; Ctrl-C stops\n", a.path.c_str(),
                 a.points(), server.session().rows().size(), a.t.size(), server.session().nextOutput().c_str());
  }
  if (o.on("open")) {
    const std::string cmd = "xdg-open '" + server.url() + "' >/dev/null 2>&1 &";
    // The browser must not inherit mscale's ignored SIGXFSZ (main.cpp): a shell cannot undo it.
    std::signal(SIGXFSZ, SIG_DFL);
    const int status = std::system(cmd.c_str());
    std::signal(SIGXFSZ, SIG_IGN);
    if (status != 0) std::fprintf(stderr, "view: could not run xdg-open; open the URL above\n");
  }
  server.run([&] { return context.interrupter().requested(); });
  context.interrupter().check();  // Ctrl-C: Interrupted, exit 128 + signal, as every Checked subcommand
  return 0;
}

}  // namespace mscale::cli
