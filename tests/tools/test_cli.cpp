// The CLI's --help against its parser: every option CLI11 accepts is in the subcommand's --help
// with its help text and default, and mscale --help lists every subcommand (issue 15 §3).
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "commands.h"
#include "support/test_support.h"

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
  ASSERT_EQ(all.size(), 11u);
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
