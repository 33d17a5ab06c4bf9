// mscale view (lib/mscale/view): the server's guards, its binary endpoints and its save, bitwise
// against `mscale edit`, over HTTP to a server started in this process, and the CLI's URL line.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <regex>
#include <sstream>
#include <thread>

#include "mscale/app/analysis_file.h"
#include "mscale/app/view_data.h"
#include "mscale/core/error.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "mscale/view/server.h"
#include "support/test_support.h"

namespace mscale {
namespace {

/// The context of the servers under test: all cores, its own interrupter, silent.
const RunContext& context() {
  static const RunContext c;
  return c;
}

/// A 40 x 40 sheet on two plane waves with red, green and blue (test::attributedSheet), analysed
/// at 6 scales once for every test of this file.
const std::string& analysis() {
  static const std::string path = [] {
    const auto dir = test::tempDir("view");
    io::writeScan(dir + "/sheet.ply", test::attributedSheet(40, 0.01));
    const auto r = test::runMscale("analyze '" + dir + "/sheet.ply' -o '" + dir + "/sheet.h5' --scales 6 --quiet");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return dir + "/sheet.h5";
  }();
  return path;
}

/// A server on a free loopback port, serving in a thread for the test's life.
struct Running {
  view::Server server;
  std::thread thread;
  explicit Running(view::ServerOptions o = {}, const std::string& path = analysis())
      : server(context(), path, std::move(o)), thread([this] { server.run(); }) {}
  ~Running() {
    server.stop();
    thread.join();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", server.port());
    c.set_read_timeout(60, 0);
    return c;
  }
  std::string q(const std::string& path) const {
    return path + (path.find('?') == std::string::npos ? "?" : "&") + "token=" + server.token();
  }
};

int status(const httplib::Result& r) { return r ? r->status : -1; }

std::vector<float> floats(const httplib::Result& r) {
  std::vector<float> v;
  if (!r || r->status != 200 || r->body.size() % 4 != 0) return v;
  v.resize(r->body.size() / 4);
  std::memcpy(v.data(), r->body.data(), r->body.size());
  return v;
}

/// The bytes of a PLY with its header comment lines left out (they name the command).
std::string withoutComments(const std::string& path) {
  const std::string text = test::readText(path);
  const size_t end = text.find("end_header\n");
  if (end == std::string::npos) return "no header: " + path;
  std::istringstream header(text.substr(0, end));
  std::string out, line;
  while (std::getline(header, line))
    if (line.rfind("comment", 0) != 0) out += line + "\n";
  return out + text.substr(end);
}

TEST(ViewServer, EveryApiCallAndThePageNeedTheToken) {
  Running s;
  auto c = s.client();
  EXPECT_EQ(s.server.token().size(), 32u);
  EXPECT_EQ(status(c.Get("/api/meta")), 403);
  EXPECT_EQ(status(c.Get("/api/meta?token=" + std::string(32, '0'))), 403);
  EXPECT_EQ(status(c.Get("/api/meta?token=" + s.server.token().substr(0, 31))), 403);
  EXPECT_EQ(status(c.Get("/api/positions")), 403);
  EXPECT_EQ(status(c.Post("/api/save", "{\"edits\":[{\"region\":0,\"gains\":[1,1]}]}", "application/json")), 403);
  EXPECT_EQ(status(c.Get("/")), 403);
  EXPECT_EQ(status(c.Get(s.q("/"))), 200);
  EXPECT_EQ(status(c.Get(s.q("/api/meta"))), 200);
  EXPECT_EQ(status(c.Get("/api/meta", {{"X-Mscale-Token", s.server.token()}})), 200);
  // Two servers, two tokens.
  Running other;
  EXPECT_NE(other.server.token(), s.server.token());
  EXPECT_EQ(status(c.Get("/api/meta?token=" + other.server.token())), 403);
}

TEST(ViewServer, AHostHeaderOtherThanTheBoundAddressIsRefused) {
  Running s;
  auto c = s.client();
  const std::string port = std::to_string(s.server.port());
  EXPECT_EQ(status(c.Get(s.q("/api/meta"), {{"Host", "evil.example:" + port}})), 403);
  EXPECT_EQ(status(c.Get(s.q("/api/meta"), {{"Host", "evil.example"}})), 403);
  EXPECT_EQ(status(c.Get(s.q("/api/meta"), {{"Host", "127.0.0.1:1"}})), 403);
  EXPECT_EQ(status(c.Get("/viewer.js", {{"Host", "evil.example:" + port}})), 403);
  EXPECT_EQ(status(c.Get(s.q("/api/meta"), {{"Host", "localhost:" + port}})), 200);
  EXPECT_EQ(status(c.Get(s.q("/api/meta"), {{"Host", "127.0.0.1:" + port}})), 200);
  // An address names no one (rebinding needs a name): what a browser elsewhere sends to 0.0.0.0.
  EXPECT_EQ(status(c.Get(s.q("/api/meta"), {{"Host", "192.0.2.7:" + port}})), 200);
  EXPECT_EQ(status(c.Get(s.q("/api/meta"), {{"Host", "[::1]:" + port}})), 200);
  EXPECT_EQ(status(c.Get(s.q("/api/meta"), {{"Host", "::1:" + port}})), 403);
  EXPECT_EQ(status(c.Get(s.q("/api/meta"), {{"Host", "192.0.2.7.evil.example:" + port}})), 403);
  EXPECT_EQ(status(c.Get(s.q("/api/meta"), {{"Host", "LocalHost:" + port}})), 200);  // names have no case
  EXPECT_EQ(status(c.Get(s.q("/api/meta"), {{"Host", "localhost"}})), 403);  // no port: only for port 80
}

// A port in use, and a host that is empty, names nothing or is not this machine's: exit 2 (a
// UsageError), where httplib's SO_REUSEPORT let a second server share the port.
TEST(ViewServer, APortInUseAndABadHostAreRefused) {
  Running s;
  view::ServerOptions same;
  same.port = s.server.port();
  try {
    view::Server second(context(), analysis(), same);
    ADD_FAILURE() << "a second server bound port " << same.port;
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("is in use"), std::string::npos) << e.what();
  }
  for (const char* host : {"", "nonsense.invalid", "192.0.2.1"}) {
    view::ServerOptions o;
    o.host = host;
    EXPECT_THROW(view::Server(context(), analysis(), o), UsageError) << "host '" << host << "'";
  }
}

TEST(ViewServer, AnIpv6HostIsInBracketsInTheUrl) {
  view::ServerOptions o;
  o.host = "::1";
  try {
    view::Server probe(context(), analysis(), o);
  } catch (const UsageError& e) {
    GTEST_SKIP() << "no IPv6 loopback here: " << e.what();
  }
  Running s(o);
  EXPECT_EQ(s.server.url(), "http://[::1]:" + std::to_string(s.server.port()) + "/?token=" + s.server.token());
  httplib::Client c("::1", s.server.port());
  EXPECT_EQ(status(c.Get(s.q("/api/meta"))), 200);
}

TEST(ViewServer, BindsLoopbackByDefault) {
  Running s;
  EXPECT_EQ(view::ServerOptions{}.host, "127.0.0.1");
  EXPECT_EQ(s.server.url(), "http://127.0.0.1:" + std::to_string(s.server.port()) + "/?token=" + s.server.token());
  // Nothing answers on the machine's other addresses: connect to the loopback's neighbour
  // 127.0.0.2 (same machine, another address) and get no connection.
  httplib::Client other("127.0.0.2", s.server.port());
  other.set_connection_timeout(2, 0);
  EXPECT_FALSE(other.Get(s.q("/api/meta")));
}

TEST(ViewServer, LargeBodiesGet413AndUnknownPaths404) {
  view::ServerOptions o;
  o.maxBody = 4096;
  Running s(o);
  auto c = s.client();
  EXPECT_EQ(status(c.Post(s.q("/api/region"), std::string(4097, ' '), "text/plain")), 413);
  EXPECT_EQ(status(c.Post(s.q("/api/save"), std::string(100000, ' '), "application/json")), 413);
  for (const char* p : {"/etc/passwd", "/api/nothing", "/../web/index.html", "/web/viewer.js", "/index.htm"})
    EXPECT_EQ(status(c.Get(s.q(p))), 404) << p;
  EXPECT_EQ(status(c.Get("/viewer.js")), 200);
  EXPECT_EQ(status(c.Get("/style.css")), 200);
}

TEST(ViewServer, NoRequestNamesAFile) {
  Running s;
  auto c = s.client();
  // Regions that read files are refused; only shapes are picked.
  for (const char* spec : {"ids:/etc/passwd", "ply:/etc/passwd", "/etc/passwd"}) {
    const auto r = c.Post(s.q("/api/region"), spec, "text/plain");
    EXPECT_EQ(status(r), 400) << spec;
  }
  // A save that names a path saves where the server decides, FILE.edited.ply beside the input.
  const std::string stem = analysis().substr(0, analysis().size() - 3);
  std::remove((stem + ".edited.ply").c_str());
  std::remove((stem + ".edited-2.ply").c_str());
  const auto r = c.Post(s.q("/api/save"), R"({"edits":[{"region":0,"gains":[1,1,1]}],"path":"/tmp/evil.ply","output":"/tmp/evil.ply"})",
                        "application/json");
  ASSERT_EQ(status(r), 200) << (r ? r->body : "");
  EXPECT_NE(r->body.find(stem + ".edited.ply"), std::string::npos) << r->body;
  EXPECT_TRUE(test::fileExists(stem + ".edited.ply"));
  EXPECT_FALSE(test::fileExists("/tmp/evil.ply"));
  // The next save does not replace it.
  const auto r2 = c.Post(s.q("/api/save"), R"({"edits":[{"region":0,"gains":[1,1,1]}]})", "application/json");
  ASSERT_EQ(status(r2), 200);
  EXPECT_NE(r2->body.find(stem + ".edited-2.ply"), std::string::npos) << r2->body;
  // A region is a whole number: 1.5 was read as region 1, -1 as a huge one.
  for (const char* region : {"1.5", "-1", "\"0\""}) {
    const auto bad = c.Post(s.q("/api/save"), std::string(R"({"edits":[{"region":)") + region + R"(,"gains":[1,1,1]}]})",
                            "application/json");
    EXPECT_EQ(status(bad), 400) << region;
    if (bad) {
      EXPECT_NE(bad->body.find("region must be a region id"), std::string::npos) << bad->body;
    }
  }
}

TEST(ViewServer, PositionsAreInTheLocalFrameAndASubsampleAboveTheBudget) {
  view::ServerOptions o;
  o.session.budget = 500;  // 1600 points: every 4th
  Running s(o);
  auto c = s.client();
  const auto& a = s.server.session().analysis();
  const auto& rows = s.server.session().rows();
  ASSERT_EQ(rows.size(), 400u);
  for (size_t k = 0; k < rows.size(); ++k) ASSERT_EQ(rows[k], 4 * k);
  const auto p = floats(c.Get(s.q("/api/positions")));
  ASSERT_EQ(p.size(), 3 * rows.size());
  const auto& ctr = s.server.session().centre();
  for (size_t k = 0; k < rows.size(); ++k)
    for (size_t j = 0; j < 3; ++j) ASSERT_EQ(p[3 * k + j], float(a.positions[3 * rows[k] + j] - ctr[j]));
  const auto meta = c.Get(s.q("/api/meta"));
  ASSERT_EQ(status(meta), 200);
  EXPECT_NE(meta->body.find("\"shown\": 400"), std::string::npos) << meta->body;
  EXPECT_NE(meta->body.find("\"rgb\": true"), std::string::npos) << meta->body;
  // Colours: red / 255 of the shown rows.
  const auto rgb = floats(c.Get(s.q("/api/field?name=rgb")));
  ASSERT_EQ(rgb.size(), 3 * rows.size());
  const auto sheet = test::attributedSheet(40, 0.01);
  const auto* red = sheet.attribute("red");
  ASSERT_NE(red, nullptr);
  for (size_t k = 0; k < rows.size(); ++k) ASSERT_EQ(rgb[3 * k], float(red->values[rows[k]] / 255)) << k;
  EXPECT_EQ(floats(c.Get(s.q("/api/field?name=kappa&level=2"))).size(), rows.size());
  EXPECT_EQ(status(c.Get(s.q("/api/field?name=kappa&level=6"))), 400);  // 6 levels: 0..5
  EXPECT_EQ(status(c.Get(s.q("/api/field?name=/etc/passwd&level=0"))), 400);
  EXPECT_EQ(status(c.Get(s.q("/api/bands?region=9"))), 400);
}

TEST(ViewServer, ARegionsBandsAreThoseOfScalesRoi) {
  Running s;
  auto c = s.client();
  const std::string roi = "sphere:0.2,0.2,0,0.12";
  const auto r = c.Post(s.q("/api/region"), roi, "text/plain");
  ASSERT_EQ(status(r), 200) << (r ? r->body : "");
  const auto dir = test::tempDir("view-scales");
  const auto cli = test::runMscale("scales '" + analysis() + "' --roi " + roi + " --json '" + dir + "/s.json' --quiet");
  ASSERT_EQ(cli.exitCode, 0) << cli.err;
  const std::string expected = "{\"id\":1,\"roi\":\"" + roi + "\",\"scales\":" + test::readText(dir + "/s.json") + "}";
  EXPECT_EQ(r->body, expected);
  const auto svg = c.Get(s.q("/api/figure?region=1"));
  ASSERT_EQ(status(svg), 200);
  EXPECT_EQ(svg->get_header_value("Content-Type"), "image/svg+xml");
  EXPECT_NE(svg->body.find("<svg"), std::string::npos);
}

TEST(ViewServer, BandSumsRebuildAGlobalEdit) {
  // P = P^L + sum_b (g_b - 1) S_b, what the vertex shader computes, against `mscale edit`
  // (float32 sums: to 1e-6 of the sheet's size).
  Running s;
  auto c = s.client();
  const auto& a = s.server.session().analysis();
  const auto region = c.Get(s.q("/api/region?id=0"));
  ASSERT_EQ(status(region), 200);
  const auto S = floats(c.Get(s.q("/api/bands?region=0")));
  const size_t n = a.points(), B = S.size() / (3 * n);
  ASSERT_EQ(S.size(), 3 * n * B);
  ASSERT_GE(B, 2u);
  // Summed from the displacements kept in memory (the second call), the same bits as read in blocks.
  EXPECT_EQ(floats(c.Get(s.q("/api/bands?region=0"))), S);
  EXPECT_EQ(app::bandSums(a, s.server.session().bands(0), s.server.session().rows()), S);
  std::vector<double> g(B);
  std::string gains;
  for (size_t b = 0; b < B; ++b) g[b] = 0.5 + double(b), gains += (b ? "," : "") + std::to_string(g[b]);
  const auto dir = test::tempDir("view-bands");
  const auto cli = test::runMscale("edit '" + analysis() + "' --gains " + gains + " -o '" + dir + "/e.ply' --no-normals --quiet");
  ASSERT_EQ(cli.exitCode, 0) << cli.err;
  const auto e = io::readScan(dir + "/e.ply");
  ASSERT_EQ(e.size(), n);
  double worst = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < 3; ++j) {
      double p = a.positions[3 * i + j];
      for (size_t b = 0; b < B; ++b) p += (g[b] - 1) * double(S[(i * B + b) * 3 + j]);
      worst = std::max(worst, std::abs(p - e.positions[3 * i + j]));
    }
  EXPECT_LT(worst, 1e-6);
}

TEST(ViewServer, SavingOneEditIsBitwiseMscaleEdit) {
  view::ServerOptions o;
  const auto dir = test::tempDir("view-save");
  o.session.output = dir + "/view.ply";
  Running s(o);
  auto c = s.client();
  const std::string roi = "box:0.05,0.1,-1,0.25,0.3,1";
  const auto r = c.Post(s.q("/api/region"), roi, "text/plain");
  ASSERT_EQ(status(r), 200);
  const auto& bands = s.server.session().bands(1);
  std::string gains, json;
  for (size_t b = 0; b < bands.size(); ++b) {
    const double g = b == 0 ? 1.0 : 2.5 - 0.75 * double(b);
    gains += (b ? "," : "") + std::to_string(g);
  }
  const auto saved = c.Post(s.q("/api/save"), "{\"edits\":[{\"region\":1,\"gains\":[" + gains + "],\"falloff\":0.05}],\"h5\":true}",
                            "application/json");
  ASSERT_EQ(status(saved), 200) << (saved ? saved->body : "");
  const auto cli = test::runMscale("edit '" + analysis() + "' --roi " + roi + " --gains " + gains + " --falloff 0.05 -o '" + dir +
                                   "/edit.ply' --h5 '" + dir + "/edit.h5' --quiet");
  ASSERT_EQ(cli.exitCode, 0) << cli.err;
  const auto mine = withoutComments(dir + "/view.ply"), theirs = withoutComments(dir + "/edit.ply");
  EXPECT_GT(mine.size(), 1600u * 3 * 8);
  EXPECT_TRUE(mine == theirs) << "the saved PLY differs from mscale edit's";
  // The edit moved something (a test of identical no-ops would prove little).
  const auto in = io::readScan(dir + "/view.ply");
  const auto& a = s.server.session().analysis();
  double moved = 0;
  for (size_t i = 0; i < 3 * a.points(); ++i) moved = std::max(moved, std::abs(in.positions[i] - a.positions[i]));
  EXPECT_GT(moved, 1e-5);
  // The store beside it: the same points.
  ASSERT_TRUE(test::fileExists(dir + "/view.h5"));
  const io::StoreReader mineH5(dir + "/view.h5"), theirsH5(dir + "/edit.h5");
  ASSERT_EQ(mineH5.datasets(), theirsH5.datasets());
  for (const auto& name : mineH5.datasets()) {
    if (mineH5.type(name) == theirsH5.type(name) && mineH5.dims(name) == theirsH5.dims(name) &&
        (name.rfind("/points/attributes/", 0) == 0 || name == "/mesh/faces"))
      continue;  // the input's columns copied, of integer types readDouble does not read
    EXPECT_EQ(mineH5.readDouble(name), theirsH5.readDouble(name)) << name;
  }
  EXPECT_EQ(mineH5.stringAttribute("/", "config"), theirsH5.stringAttribute("/", "config"));
}

TEST(ViewServer, SeveralEditsSumTheirChanges) {
  view::ServerOptions o;
  const auto dir = test::tempDir("view-multi");
  o.session.output = dir + "/view.ply";
  Running s(o);
  auto c = s.client();
  const std::string roi1 = "sphere:0.1,0.1,0,0.08", roi2 = "sphere:0.3,0.3,0,0.1";
  ASSERT_EQ(status(c.Post(s.q("/api/region"), roi1, "text/plain")), 200);
  ASSERT_EQ(status(c.Post(s.q("/api/region"), roi2, "text/plain")), 200);
  auto gainsOf = [&](size_t region, double g) {
    std::string t;
    const auto n = s.server.session().bands(region).size();
    for (size_t b = 0; b < n; ++b) t += (b ? "," : "") + std::to_string(b + 1 == n ? g : 1.0);
    return t;
  };
  const std::string g1 = gainsOf(1, 3.0), g2 = gainsOf(2, 0.0);
  const auto saved = c.Post(s.q("/api/save"),
                            "{\"edits\":[{\"region\":1,\"gains\":[" + g1 + "]},{\"region\":2,\"gains\":[" + g2 + "]}]}", "application/json");
  ASSERT_EQ(status(saved), 200) << (saved ? saved->body : "");
  for (int k : {1, 2}) {
    const auto r = test::runMscale("edit '" + analysis() + "' --roi " + (k == 1 ? roi1 : roi2) + " --gains " + (k == 1 ? g1 : g2) +
                                   " --no-normals -o '" + dir + "/e" + std::to_string(k) + ".ply' --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  const auto& a = s.server.session().analysis();
  const auto e1 = io::readScan(dir + "/e1.ply"), e2 = io::readScan(dir + "/e2.ply"), v = io::readScan(dir + "/view.ply");
  for (size_t i = 0; i < 3 * a.points(); ++i) {
    double p = a.positions[i];
    p += e1.positions[i] - a.positions[i];
    p += e2.positions[i] - a.positions[i];
    ASSERT_EQ(v.positions[i], p) << i;
  }
  EXPECT_NE(test::readText(dir + "/view.ply").find("comment 2 edits, their changes summed"), std::string::npos);
  // The one-edit store cannot record two.
  const auto h5 = c.Post(s.q("/api/save"), "{\"edits\":[{\"region\":1,\"gains\":[" + g1 + "]},{\"region\":2,\"gains\":[" + g2 + "]}],\"h5\":true}",
                         "application/json");
  EXPECT_EQ(status(h5), 400);
  EXPECT_EQ(status(c.Post(s.q("/api/save"), "{\"edits\":[{\"region\":1,\"gains\":[1]}]}", "application/json")), 400);  // gain count
  EXPECT_EQ(status(c.Post(s.q("/api/save"), "not json", "application/json")), 400);
}

TEST(ViewServer, NotAnAnalysisIsRefusedNamingTheFile) {
  const auto dir = test::tempDir("view-bad");
  test::writeText(dir + "/x.h5", "not hdf5");
  try {
    view::Server s(context(), dir + "/x.h5", {});
    FAIL() << "opened";
  } catch (const Error& e) {
    EXPECT_EQ(e.exitCode(), 2);
    EXPECT_NE(std::string(e.what()).find(dir + "/x.h5"), std::string::npos) << e.what();
  }
  test::expectRefused("view '" + dir + "/x.h5'", dir + "/x.h5");
  test::expectRefused("view '" + analysis() + "' --budget 2Q", "--budget");
  test::expectRefused("view '" + analysis() + "' -o '" + dir + "/out.txt'", "-o");
}

TEST(ViewCli, PrintsTheUrlFirstAndStopsOnSigint) {
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    dup2(out[1], 1);
    close(out[0]);
    execl(MSCALE_BINARY, MSCALE_BINARY, "view", analysis().c_str(), "--port", "0", (char*)nullptr);
    _exit(127);
  }
  close(out[1]);
  std::string first;
  char ch;
  while (read(out[0], &ch, 1) == 1 && ch != '\n') first += ch;
  std::smatch m;
  ASSERT_TRUE(std::regex_match(first, m, std::regex("URL: http://127\\.0\\.0\\.1:([0-9]+)/\\?token=([0-9a-f]{32})"))) << first;
  httplib::Client c("127.0.0.1", std::stoi(m[1]));
  const auto r = c.Get("/api/meta?token=" + m[2].str());
  EXPECT_EQ(status(r), 200);
  EXPECT_EQ(status(c.Get("/api/meta")), 403);
  kill(pid, SIGINT);
  int st = 0;
  waitpid(pid, &st, 0);
  close(out[0]);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
}

}  // namespace
}  // namespace mscale
