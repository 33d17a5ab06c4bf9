// The HDF5 layout declared once (io/store_layout.h) against what the CLI writes and what
// docs/hdf5-layout.md says: every dataset of every store is declared, with its type, rank,
// description and units, and the page lists every declaration.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_writer.h"
#include "mscale/io/store_layout.h"
#include "support/test_support.h"

using namespace mscale;

namespace {

/// The declarations of `path` that `command` writes.
std::vector<const io::DatasetSpec*> declared(const std::string& path, const std::string& command) {
  std::vector<const io::DatasetSpec*> out;
  for (const io::DatasetSpec* s : io::storeLayout()) {
    std::istringstream writers(s->writers);
    std::set<std::string> w{std::istream_iterator<std::string>(writers), {}};
    if (w.count(command) && path == s->path) out.push_back(s);
  }
  return out;
}

/// Every dataset of the store `file` written by `command` matches one declaration.
void expectDeclared(const std::string& file, const std::string& command) {
  SCOPED_TRACE(command + ": " + file);
  io::StoreReader r(file);
  const auto names = r.datasets();
  ASSERT_FALSE(names.empty());
  for (const std::string& d : names) {
    const bool attribute = d.rfind("/points/attributes/", 0) == 0;
    const auto specs = declared(attribute ? "/points/attributes/NAME" : d, command);
    ASSERT_FALSE(specs.empty()) << d << " is not declared for `" << command << "` in io/store_layout.cpp";
    const std::string description = r.stringAttribute(d, "description");
    const std::string units = r.hasAttribute(d, "units") ? r.stringAttribute(d, "units") : "";
    bool match = false;
    for (const io::DatasetSpec* s : specs)
      match |= (attribute || (r.type(d) == s->type && description == s->description && units == s->units)) &&
               r.dims(d).size() == s->rank();
    EXPECT_TRUE(match) << d << ": " << io::h5TypeName(r.type(d)) << ", rank " << r.dims(d).size() << ", \""
                       << description << "\" [" << units << "] matches no declaration";
    if (attribute) {
      EXPECT_EQ(description.rfind("per-point attribute '", 0), 0u) << d;
    }
  }
}

}  // namespace

TEST(StoreLayout, EveryDeclarationIsWellFormedAndListedInTheDocs) {
  std::ifstream in(std::string(MSCALE_SOURCE_DIR) + "/docs/hdf5-layout.md");
  ASSERT_TRUE(in) << "docs/hdf5-layout.md";
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("| /", 0) == 0) rows.push_back(line);
  std::set<std::pair<std::string, std::string>> seen;
  for (const io::DatasetSpec* s : io::storeLayout()) {
    SCOPED_TRACE(s->path);
    EXPECT_EQ(s->path[0], '/');
    EXPECT_FALSE(std::string(s->description).empty());
    EXPECT_FALSE(std::string(s->writers).empty());
    EXPECT_TRUE(seen.insert({s->path, s->writers}).second) << "declared twice for the same subcommands";
    // The page's row: its first cell names the dataset (alone, or in a list such as
    // "/curvature/k1, /curvature/k2"), the second gives "<shape> <type>".
    const std::string path = s->path, group = path.substr(0, path.rfind('/') + 1), leaf = path.substr(path.rfind('/') + 1);
    const std::string typed = std::string(s->shape) + (path == "/points/attributes/NAME" ? "" : std::string(" ") + io::h5TypeName(s->type));
    bool listed = false;
    for (const std::string& row : rows) {
      const std::string first = row.substr(2, row.find(" |", 2) - 2);
      const bool names = first.find(path) != std::string::npos ||
                         (first.find(group + "{") != std::string::npos && first.find(leaf) != std::string::npos);
      listed |= names && row.find(typed) != std::string::npos;
    }
    EXPECT_TRUE(listed) << "docs/hdf5-layout.md has no row for " << path << " with \"" << typed << "\"";
  }
}

TEST(StoreLayout, TheStoresOfEverySubcommandHoldOnlyDeclaredDatasets) {
  const std::string dir = test::tempDir("layout");
  io::writeScan(dir + "/sheet.ply", test::attributedSheet(40, 0.025));
  ASSERT_EQ(test::runMscale("normals " + dir + "/sheet.ply -o " + dir + "/n.h5 --quiet").exitCode, 0);
  expectDeclared(dir + "/n.h5", "normals");
  ASSERT_EQ(test::runMscale("analyze " + dir + "/sheet.ply -o " + dir + "/a.h5 --scales 4 --quiet").exitCode, 0);
  expectDeclared(dir + "/a.h5", "analyze");
  ASSERT_EQ(test::runMscale("edit " + dir + "/a.h5 --levels 1,0,1,1 -o " + dir + "/e.ply --h5 " + dir + "/e.h5 --quiet").exitCode, 0);
  expectDeclared(dir + "/e.h5", "edit");
  MSCALE_REQUIRE_DATA(mesh, "meshes/fandisk.obj");
  ASSERT_EQ(test::runMscale("curvature " + mesh + " -o " + dir + "/c.h5 --radii 0.05 --quiet").exitCode, 0);
  expectDeclared(dir + "/c.h5", "curvature");
  ASSERT_EQ(test::runMscale("igss " + mesh + " -o " + dir + "/g.h5 --steps 20 --quiet").exitCode, 0);
  expectDeclared(dir + "/g.h5", "igss");
}
