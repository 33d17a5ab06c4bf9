// The CLI's --help against its parser (every option CLI11 accepts is in the subcommand's --help
// with its help text and default; mscale --help lists every subcommand), and configs/*.toml
// against the typed parameters (issue 15 §3).
#include <gtest/gtest.h>

#include <array>
#include <set>
#include <sstream>

#include "commands.h"
#include "mscale/app/export_fields.h"
#include "mscale/core/error.h"
#include "mscale/fit/normal_params.h"
#include "mscale/igss/igss_params.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/multiscale/analyze_params.h"
#include "mscale/multiscale/scale_cluster_params.h"
#include "mscale/salient/salient_params.h"
#include "mscale/simplify/simplify_params.h"
#include "mscale/synth/shape_params.h"
#include "support/test_support.h"
#include "mscale/volume/curvature_params.h"

using namespace mscale;

namespace {
/// The lines of `text` that name `name` as an option or argument: the name as a whole word.
std::vector<std::string> linesNaming(const std::string& text, const std::string& name) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    for (size_t at = line.find(name); at != std::string::npos; at = line.find(name, at + 1)) {
      const size_t end = at + name.size();
      const bool before = at == 0 || line[at - 1] == ' ' || line[at - 1] == ',';
      const bool after = end == line.size() || line[end] == ' ' || line[end] == ',';
      if (before && after) {
        out.push_back(line);
        break;
      }
    }
  }
  return out;
}
}  // namespace

TEST(Cli, EveryHelpListsEveryOptionTheParserAccepts) {
  const auto all = cli::allCommandLines();
  ASSERT_EQ(all.size(), 12u);  // the subcommands of tools/main.cpp
  for (const auto& c : all) {
    SCOPED_TRACE("mscale " + c.command());
    const auto run = test::runMscale(c.command() + " --help");
    EXPECT_EQ(run.exitCode, 0);
    EXPECT_EQ(run.err, "");
    // The binary prints the help of the very parser it parses with.
    EXPECT_EQ(run.out, c.helpText());
    EXPECT_EQ(run.out.rfind("usage: mscale " + c.command() + " ", 0), 0u) << run.out;
    const auto accepted = c.accepted();
    ASSERT_GT(accepted.size(), 1u);
    for (const auto& a : accepted) {
      EXPECT_FALSE(a.help.empty()) << a.names.front() << " has no help";
      for (const auto& name : a.names) {
        const auto lines = linesNaming(run.out, name);
        ASSERT_FALSE(lines.empty()) << name << " is accepted but not in --help:\n" << run.out;
        bool withHelp = false, withDefault = a.dflt.empty();
        for (const auto& l : lines) {
          withHelp |= l.find(a.help) != std::string::npos;
          withDefault |= l.find("(default " + a.dflt + ")") != std::string::npos;
        }
        EXPECT_TRUE(withHelp) << name << ": its help '" << a.help << "' is not on its line";
        EXPECT_TRUE(withDefault) << name << ": its default " << a.dflt << " is not on its line";
      }
    }
  }
}

TEST(Cli, HelpComesFirstOnlyWhenTheArgumentsParse) {
  // As before CLI11: a bad option is refused even beside --help; a missing argument is not.
  EXPECT_EQ(test::runMscale("normals --help --bogus").exitCode, 2);
  EXPECT_EQ(test::runMscale("normals --bogus --help").exitCode, 2);
  EXPECT_EQ(test::runMscale("normals --help").exitCode, 0);
  test::expectRefused("normals in.ply -o", "--output needs a value (OUT)");
  test::expectRefused("normals in.ply --bogus", "unknown option '--bogus'");
  test::expectRefused("info a.ply b.ply", "unexpected argument 'b.ply'");
  test::expectRefused("info", "missing argument FILE");
  test::expectRefused("synth sphere -n 5 --quiet=1", "--quiet takes no value");
}

TEST(Cli, TopLevelHelpListsExactlyTheSubcommands) {
  const auto run = test::runMscale("--help");
  ASSERT_EQ(run.exitCode, 0);
  std::set<std::string> listed, parsed;
  std::istringstream in(run.out.substr(run.out.find("commands:")));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line) && !line.empty()) listed.insert(line.substr(2, line.find(' ', 2) - 2));
  for (const auto& c : cli::allCommandLines()) parsed.insert(c.command());
  EXPECT_EQ(listed, parsed);
}

// --- configs/<table>.toml: every parameter with its default (DESIGN §6) ---

namespace {
std::string configPath(const std::string& table) { return std::string(MSCALE_SOURCE_DIR) + "/configs/" + table + ".toml"; }

/// Every key of `keys` (comma-separated) is set in the file: "key = " at the start of a line.
void expectEveryKeySet(const std::string& table, const std::string& keys) {
  const std::string text = "\n" + test::readText(configPath(table));
  for (size_t a = 0; a < keys.size();) {
    size_t b = keys.find(',', a);
    if (b == std::string::npos) b = keys.size();
    const std::string key = keys.substr(a, b - a);
    EXPECT_NE(text.find("\n" + key + " = "), std::string::npos) << "configs/" << table << ".toml does not set " << key;
    a = b + 1;
  }
}
}  // namespace

TEST(Configs, EachFileParsesToExactlyTheDefaults) {
  using namespace mscale;
  EXPECT_TRUE(fit::NormalParams::fromConfig(fit::NormalParams::loadConfig(configPath("normals"))) == fit::NormalParams());
  EXPECT_TRUE(multiscale::AnalyzeParams::fromConfig(multiscale::AnalyzeParams::loadConfig(configPath("analyze"))) ==
              multiscale::AnalyzeParams());
  EXPECT_TRUE(salient::SalientOptions::fromConfig(salient::SalientOptions::loadConfig(configPath("salient"))) ==
              salient::SalientOptions());
  EXPECT_TRUE(volume::CurvatureOptions::fromConfig(volume::CurvatureOptions::loadConfig(configPath("curvature"))) ==
              volume::CurvatureOptions());
  EXPECT_TRUE(igss::IgssOptions::fromConfig(igss::IgssOptions::loadConfig(configPath("igss"))) == igss::IgssOptions());
  for (const char* table : {"scales", "edit"})
    EXPECT_TRUE(multiscale::ScaleClusterParams::fromConfig(multiscale::ScaleClusterParams::loadConfig(configPath(table), table)) ==
                multiscale::ScaleClusterParams())
        << table;
  EXPECT_TRUE(simplify::SimplifyParams::fromConfig(simplify::SimplifyParams::loadConfig(configPath("simplify"))) ==
              simplify::SimplifyParams());
  expectEveryKeySet("simplify", simplify::SimplifyParams::configKeys());
  EXPECT_TRUE(synth::ShapeParams::fromConfig(synth::ShapeParams::loadConfig(configPath("synth"))) == synth::ShapeParams());
  expectEveryKeySet("synth", synth::ShapeParams::configKeys());
  expectEveryKeySet("normals", fit::NormalParams::configKeys());
  expectEveryKeySet("analyze", multiscale::AnalyzeParams::configKeys());
  expectEveryKeySet("salient", salient::SalientOptions::configKeys());
  expectEveryKeySet("curvature", volume::CurvatureOptions::configKeys());
  expectEveryKeySet("igss", igss::IgssOptions::configKeys());
  expectEveryKeySet("scales", multiscale::ScaleClusterParams::configKeys());
  expectEveryKeySet("edit", multiscale::ScaleClusterParams::configKeys());
  // export, info and view: their files leave every default as it is.
  const auto q = app::ExportRequest::fromConfig(Config::load(configPath("export"), "export", app::ExportRequest::configKeys()));
  EXPECT_TRUE(q.fields.empty() && !q.fieldsGiven && !q.scale);
  EXPECT_EQ(Config::load(configPath("info"), "info", "json").boolean("json"), std::optional<bool>(false));
  const Config view = Config::load(configPath("view"), "view", "port,host,budget");
  EXPECT_EQ(view.number("port"), std::optional<double>(0));
  EXPECT_EQ(view.text("host"), std::optional<std::string>("127.0.0.1"));
  EXPECT_EQ(view.text("budget"), std::optional<std::string>("2M"));
}

TEST(Configs, AnExportTableWritesWhatItsFlagsWrite) {
  const auto dir = test::tempDir("configs-export");
  ASSERT_EQ(test::runMscale("synth plane-waves -n 2000 -o " + dir + "/w.ply --quiet").exitCode, 0);
  ASSERT_EQ(test::runMscale("analyze " + dir + "/w.ply -o " + dir + "/a.h5 --scales 4 --quiet").exitCode, 0);
  ASSERT_EQ(test::runMscale("export " + dir + "/a.h5 -o " + dir + "/flags.ply --field beta,,tau --scale 2").exitCode, 0);
  test::writeText(dir + "/e.toml", "[export]\nfield = \"beta,,tau\"\nscale = 2\n");
  ASSERT_EQ(test::runMscale("export " + dir + "/a.h5 -o " + dir + "/file.ply --config " + dir + "/e.toml").exitCode, 0);
  // The same PLY but for the command in its header; a flag overrides the table.
  auto body = [](const std::string& text) { return text.substr(text.find("end_header")); };
  EXPECT_EQ(body(test::readText(dir + "/flags.ply")), body(test::readText(dir + "/file.ply")));
  ASSERT_EQ(test::runMscale("export " + dir + "/a.h5 -o " + dir + "/over.ply --config " + dir + "/e.toml --scale 9").exitCode, 2);
  test::writeText(dir + "/bad.toml", "[export]\nscale = 1.5\n");
  test::expectRefused("export " + dir + "/a.h5 -o " + dir + "/x.ply --config " + dir + "/bad.toml", "scale must be a whole number");
}

TEST(Configs, AChangedValueIsReadAndTheStoredTableReadsBackTheSame) {
  using namespace mscale;
  const auto dir = test::tempDir("configs");
  test::writeText(dir + "/c.toml", "[curvature]\nradii = [0.2, 0.05]\nabsolute = true\nvoxels_per_radius = 12\nengine = \"vdb\"\n");
  const auto c = volume::CurvatureOptions::fromConfig(volume::CurvatureOptions::loadConfig(dir + "/c.toml"));
  EXPECT_EQ(c.radii, (std::vector<double>{0.2, 0.05}));
  EXPECT_FALSE(c.normalisedRadii);
  EXPECT_EQ(c.voxelsPerRadius, 12);
  EXPECT_EQ(c.engine, volume::CurvatureOptions::Engine::OpenVdb);
  // toToml() is a --config that gives the same parameters back.
  test::writeText(dir + "/back.toml", c.toToml());
  EXPECT_TRUE(volume::CurvatureOptions::fromConfig(volume::CurvatureOptions::loadConfig(dir + "/back.toml")) == c);
  igss::IgssOptions g;
  g.flow.steps = 40, g.flow.dt = 1e-7, g.flow.scheme = ricci::TimeScheme::Explicit, g.keypoints.minT = 0.125;
  test::writeText(dir + "/g.toml", g.toToml());
  EXPECT_TRUE(igss::IgssOptions::fromConfig(igss::IgssOptions::loadConfig(dir + "/g.toml")) == g);
  multiscale::AnalyzeParams a;
  a.scales = 12, a.scaleMin = {0.5, false}, a.pertinence.HV = 3, a.projection.maxIterations = 4;
  test::writeText(dir + "/a.toml", a.toToml());
  EXPECT_TRUE(multiscale::AnalyzeParams::fromConfig(multiscale::AnalyzeParams::loadConfig(dir + "/a.toml")) == a);
  // A fraction where a count is meant is refused, not cut, naming the file and the line (the
  // value came from there, not from the flag the message names).
  test::writeText(dir + "/bad.toml", "[igss]\n# steps\nsteps = 2.5\n");
  try {
    igss::IgssOptions::fromConfig(igss::IgssOptions::loadConfig(dir + "/bad.toml"));
    ADD_FAILURE() << "steps = 2.5 was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir + "/bad.toml: line 3: 'steps': --steps must be >= 2") << e.what();
  }
  test::writeText(dir + "/view.toml", "[view]\nport = 70000\n");
  const auto v = test::runMscale("view '" + dir + "/nope.h5' --config '" + dir + "/view.toml'");
  EXPECT_EQ(v.exitCode, 2);
  EXPECT_NE(v.err.find("view.toml: line 2: 'port': --port must be in [0, 65535]"), std::string::npos) << v.err;
}

TEST(Configs, EverySubcommandWithATableRefusesAnUnknownKeyNamingFileAndLine) {
  const auto dir = test::tempDir("configs-unknown");
  const std::string mesh = std::string(MSCALE_SOURCE_DIR) + "/tests/tools/icosphere.off";
  // The subcommand, its table, and arguments that would run.
  const std::vector<std::array<std::string, 2>> runs = {
      {"normals", mesh + " -o " + dir + "/n.h5"},        {"analyze", mesh + " -o " + dir + "/a.h5"},
      {"curvature", mesh + " -o " + dir + "/c.h5"},      {"igss", mesh + " -o " + dir + "/g.h5"},
      {"salient", mesh + " -o " + dir + "/s"},           {"scales", dir + "/none.h5"},
      {"edit", dir + "/none.h5 --gains 1 -o " + dir + "/e.ply"},
      {"simplify", mesh + " --plain -o " + dir + "/m.ply"},
      {"synth", "sphere -o " + dir + "/s.ply"},
      {"export", dir + "/none.h5 -o " + dir + "/x.ply"},
      {"info", mesh},
      {"view", dir + "/none.h5"}};
  for (const auto& [command, args] : runs) {
    SCOPED_TRACE(command);
    const std::string path = dir + "/" + command + ".toml";
    test::writeText(path, "# a comment\n[" + command + "]\n\nnot_a_key = 1\n");
    const bool noQuiet = command == "export" || command == "info";  // no --quiet: export prints nothing, info only what it is asked
    const auto r = test::runMscale(command + " " + args + " --config " + path + (noQuiet ? "" : " --quiet"));
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("line 4"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("unknown key 'not_a_key'"), std::string::npos) << r.err;
    // Its own file from configs/ is taken (the run itself may then fail on its input).
    EXPECT_EQ(test::runMscale(command + " --config " + configPath(command) + " --help").exitCode, 0);
  }
}

// A value of the wrong type names its line; a folder given as --config says it is one; info
// reads its --config with --json too.
TEST(Configs, AWrongTypeNamesItsLineAndAFolderIsNotAConfig) {
  const auto dir = test::tempDir("configs-types");
  const std::string mesh = std::string(MSCALE_SOURCE_DIR) + "/tests/tools/icosphere.off";
  test::writeText(dir + "/a.toml", "[analyze]\n\nscales = \"many\"\n");
  test::expectRefused("analyze " + mesh + " -o " + dir + "/a.h5 --config " + dir + "/a.toml --quiet",
                      dir + "/a.toml: line 3: 'scales' must be a number");
  test::expectRefused("analyze " + mesh + " -o " + dir + "/a.h5 --config " + dir + " --quiet",
                      dir + ": is a folder, not a TOML configuration file");
  test::writeText(dir + "/info.toml", "[info]\njson = 3\n");
  test::expectRefused("info " + mesh + " --json --config " + dir + "/info.toml", "line 2: 'json' must be true or false");
}

TEST(Configs, FlagsOverrideTheFileAndTheOutputStoresTheValuesUsed) {
  const auto dir = test::tempDir("configs-override");
  const std::string mesh = std::string(MSCALE_SOURCE_DIR) + "/tests/tools/icosphere.off";
  test::writeText(dir + "/g.toml", "[igss]\nsteps = 8\nsave_every = 2\nmin_t = 0.125\n");
  ASSERT_EQ(test::runMscale("igss " + mesh + " -o " + dir + "/g.h5 --config " + dir + "/g.toml --steps 12 --quiet").exitCode, 0);
  const std::string config = mscale::io::StoreReader(dir + "/g.h5").stringAttribute("/", "config");
  EXPECT_NE(config.find("\nsteps = 12\n"), std::string::npos) << config;       // the flag
  EXPECT_NE(config.find("\nsave_every = 2\n"), std::string::npos) << config;   // the file
  EXPECT_NE(config.find("\nmin_t = 0.125\n"), std::string::npos) << config;    // the file
  EXPECT_NE(config.find("\ndt = 0.01"), std::string::npos) << config;          // the default
}

// A cloud under 7 points has no spacing estimate: normals and analyze still run (their fits are
// flagged unstable), and their summaries say that the spacing came from the bounds.
TEST(Cli, RunSummariesSayWhenTheSpacingCameFromTheBounds) {
  const auto dir = test::tempDir("cli_spacing");
  test::writeText(dir + "/five.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0.5 0.5 0.1\n");
  for (const std::string cmd : {"normals", "analyze"}) {
    const auto r = test::runMscale(cmd + " '" + dir + "/five.xyz' -o '" + dir + "/" + cmd + ".h5'");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find(std::string("spacing 0.634035") + cli::kSpacingFromBounds), std::string::npos) << r.err;
  }
  std::string grid;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) grid += std::to_string(0.1 * i) + " " + std::to_string(0.1 * j) + " 0\n";
  test::writeText(dir + "/grid.xyz", grid);
  const auto r = test::runMscale("normals '" + dir + "/grid.xyz' -o '" + dir + "/grid.h5'");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err.find("from the bounds"), std::string::npos) << r.err;
}

// Normals kept from the input: a zero normal is the input's "none", undefined in the output.
TEST(Cli, KeptInputNormalsThatAreZeroAreUndefined) {
  const auto dir = test::tempDir("cli_zero_normals");
  test::writeText(dir + "/zn.xyz", "0 0 0 0 0 1\n1 0 0 0 0 0\n0 1 0 0 0 1\n1 1 0 0 0 1\n2 0 0 0 0 1\n0 2 0 0 0 1\n"
                                   "2 2 0 0 0 1\n3 3 0 0 0 1\n");
  const auto r = test::runMscale("normals '" + dir + "/zn.xyz' -o '" + dir + "/zn.h5'");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("status: 0 stable, 0 unstable, 1 undefined, 7 kept from input"), std::string::npos) << r.err;
  const io::StoreReader store(dir + "/zn.h5");
  const auto status = store.readUInt8("/points/normal_status");
  EXPECT_EQ(status, (std::vector<uint8_t>{0, 2, 0, 0, 0, 0, 0, 0}));
}

// info counts a mesh's vertices that no face uses (curvature gives them status 1).
TEST(Cli, InfoCountsTheVerticesNoFaceUses) {
  const auto dir = test::tempDir("cli_info_unused");
  test::writeText(dir + "/m.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n0 1 0\n5 5 5\n6 6 6\n3 0 1 2\n");
  const auto r = test::runMscale("info '" + dir + "/m.off'");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("unused      2 vertices no face uses"), std::string::npos) << r.out;
  const auto j = test::runMscale("info --json '" + dir + "/m.off'");
  EXPECT_NE(j.out.find("\"unreferenced_vertices\": 2"), std::string::npos) << j.out;
}

// Normals that are all (0,0,0) (an exporter's "no normals") would leave every fit undefined
// in an output that looks complete: analyze and a keeping normals refuse them, info says so.
TEST(Cli, NormalsThatAreAllZeroAreRefusedAndCounted) {
  const auto dir = test::tempDir("cli_all_zero_normals");
  std::string all, half;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) {
      const std::string p = std::to_string(0.1 * i) + " " + std::to_string(0.1 * j) + " " + std::to_string(0.01 * (i % 3));
      all += p + " 0 0 0\n";
      half += p + ((i + j) % 2 ? " 0 0 0\n" : " 0 0 1\n");
    }
  test::writeText(dir + "/all.xyz", all);
  test::writeText(dir + "/half.xyz", half);
  const auto a = test::runMscale("analyze '" + dir + "/all.xyz' -o '" + dir + "/all.h5'");
  EXPECT_EQ(a.exitCode, 2) << a.err;
  EXPECT_NE(a.err.find("all 144 of its normals are (0, 0, 0)"), std::string::npos) << a.err;
  EXPECT_FALSE(test::fileExists(dir + "/all.h5"));
  const auto n = test::runMscale("normals '" + dir + "/all.xyz' -o '" + dir + "/n.h5'");
  EXPECT_EQ(n.exitCode, 2) << n.err;
  EXPECT_NE(n.err.find("add --recompute"), std::string::npos) << n.err;
  EXPECT_EQ(test::runMscale("normals '" + dir + "/all.xyz' -o '" + dir + "/n.h5' --recompute").exitCode, 0);
  // Some zero normals are the points' "none", as before.
  EXPECT_EQ(test::runMscale("analyze '" + dir + "/half.xyz' -o '" + dir + "/half.h5'").exitCode, 0);
  EXPECT_NE(test::runMscale("info '" + dir + "/half.xyz'").out.find("normals     yes (72 (0,0,0), none)"), std::string::npos);
  EXPECT_NE(test::runMscale("info --json '" + dir + "/all.xyz'").out.find("\"normals_none\": 144"), std::string::npos);
  // Collinear points without normals: analyze's normals pass finds none, and says so (not "remove
  // the nx, ny, nz properties"); the pass's file does not stay behind.
  std::string line;
  for (int i = 0; i < 40; ++i) line += std::to_string(0.1 * i) + " 0 0\n";
  test::writeText(dir + "/line.xyz", line);
  const auto l = test::runMscale("analyze '" + dir + "/line.xyz' -o '" + dir + "/line.h5'");
  EXPECT_EQ(l.exitCode, 2) << l.err;
  EXPECT_NE(l.err.find("the normals pass found no normal for any of its 40 points"), std::string::npos) << l.err;
  EXPECT_FALSE(test::fileExists(dir + "/line.h5.normals.ply"));
}

// --threads 0 is the cores the process may run on. Under `taskset -c 0` (or mpirun's binding
// of a rank to a core) an arena as wide as the machine made TBB print "The number of workers
// is currently limited to 0" at every run.
TEST(Cli, AllCoresAreTheCoresOfTheAffinityMask) {
  const auto dir = test::tempDir("cli_affinity");
  std::string grid;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) grid += std::to_string(0.1 * i) + " " + std::to_string(0.1 * j) + " 0\n";
  test::writeText(dir + "/g.xyz", grid);
  const std::string cmd = "taskset -c 0 '" + std::string(MSCALE_BINARY) + "' normals '" + dir + "/g.xyz' -o '" + dir +
                          "/g.h5' --quiet 2>'" + dir + "/err'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::readText(dir + "/err");
  EXPECT_EQ(test::readText(dir + "/err"), "");
}
