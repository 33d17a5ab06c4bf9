// The TOML configuration: values, refusals, and the non-ASCII text that toml++ 3.3.0 cannot
// take safely (found by tests/fuzz/fuzz_config).
#include <gtest/gtest.h>

#include "mscale/core/config.h"
#include "mscale/core/error.h"
#include "support/test_support.h"

using namespace mscale;

namespace {
std::string refusal(const std::string& path, const std::string& table, const std::string& known) {
  try {
    Config::load(path, table, known);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, ValuesOfTheTableAndNonAsciiCommentsAreRead) {
  const auto dir = test::tempDir("config");
  test::writeText(dir + "/a.toml",
                  "# seed 002 § 6: ten to thirty levels, ±\n[analyze]\nscales = 12  # ≤ 200\nscale_min = \"3x\"\n"
                  "note = '''#no comment'''\n[normals]\nk = 8\n");
  const auto c = Config::load(dir + "/a.toml", "analyze", "scales,scale_min,note");
  EXPECT_EQ(c.number("scales"), 12.0);
  EXPECT_EQ(c.text("scale_min"), std::string("3x"));
  EXPECT_EQ(c.text("note"), std::string("#no comment"));
  EXPECT_FALSE(c.number("k"));  // another table's key
  EXPECT_THROW(c.boolean("scales"), InputError);  // toml++ alone would read 12 as true
  EXPECT_THROW(c.number("scale_min"), InputError);
}

TEST(Config, NonAsciiOutsideCommentsIsRefusedWithItsLine) {
  const auto dir = test::tempDir("config");
  // tomlplusplus issue #190: a line-ending backslash in a multi-line string, then U+00A7, took
  // toml++ 3.3.0 to __builtin_unreachable() (undefined behaviour; UBSan aborts).
  test::writeText(dir + "/ub.toml", "[analyze]\ns = \"\"\"\\\n\xc2\xa7\"\"\"\n");
  EXPECT_NE(refusal(dir + "/ub.toml", "analyze", "s").find("ub.toml: line 3: a non-ASCII character outside a comment"),
            std::string::npos);
  // The input the fuzzer found: a lone U+00A7 where toml++ expects whitespace.
  test::writeText(dir + "/key.toml", "[analyze]\nscales = 3\xc2\xa7\n");
  EXPECT_NE(refusal(dir + "/key.toml", "analyze", "scales").find("line 2"), std::string::npos);
  // Inside a string too, escaped or not.
  test::writeText(dir + "/str.toml", "[analyze]\nscale_min = \"2x\\\xc3\xa9\"\n");
  EXPECT_NE(refusal(dir + "/str.toml", "analyze", "scale_min").find("line 2"), std::string::npos);
}

TEST(Config, SyntaxErrorsUnknownKeysAndMissingFilesNameTheFile) {
  const auto dir = test::tempDir("config");
  test::writeText(dir + "/syntax.toml", "[analyze]\nscales = = 3\n");
  EXPECT_NE(refusal(dir + "/syntax.toml", "analyze", "scales").find("syntax.toml: line 2: "), std::string::npos);
  test::writeText(dir + "/unknown.toml", "[analyze]\nscale = 3\n");
  EXPECT_NE(refusal(dir + "/unknown.toml", "analyze", "scales").find("unknown key 'scale'"), std::string::npos);
  EXPECT_NE(refusal(dir + "/none.toml", "analyze", "scales").find("none.toml: cannot open"), std::string::npos);
}
