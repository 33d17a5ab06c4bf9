// The cairo figure module: nice ticks against hand-listed values, data coordinates against the
// pixels they land on, and each format read back (PNG decoded, SVG parsed as XML, PDF's page box).
//
// How labels are checked: cairo draws text as glyph outlines (one <use> per character), never as
// <text>, so the SVG's words cannot be read from its drawing. The figure therefore writes its
// title as <title> and every text it draws, one per line, as <desc>; a test reads those with
// libxml2 and ties them to the drawing by counting the glyphs: one <use> per code point of the
// <desc> lines. A label listed but not drawn, or drawn but not listed, breaks the count.
#include <gtest/gtest.h>

#include <cmath>

#include "mscale/core/error.h"
#include "mscale/plot/figure.h"
#include "support/figure_check.h"
#include "support/test_support.h"

using namespace mscale;
using namespace mscale::plot;

namespace {
std::vector<std::string> labelsOf(const std::vector<Tick>& t) {
  std::vector<std::string> out;
  for (const auto& x : t)
    if (!x.label.empty()) out.push_back(x.label);
  return out;
}
size_t minorCount(const std::vector<Tick>& t) {
  size_t n = 0;
  for (const auto& x : t) n += x.label.empty();
  return n;
}
using Labels = std::vector<std::string>;
}  // namespace

TEST(Ticks, LinearStepsAreOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_EQ(labelsOf(niceTicks(0, 1, Scale::Linear)), (Labels{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"}));
  EXPECT_EQ(labelsOf(niceTicks(0, 7.3, Scale::Linear)), (Labels{"0", "2", "4", "6"}));
  EXPECT_EQ(labelsOf(niceTicks(-0.03, 0.05, Scale::Linear)), (Labels{"-0.02", "0.00", "0.02", "0.04"}));
  EXPECT_EQ(labelsOf(niceTicks(1200, 4100, Scale::Linear)), (Labels{"1500", "2000", "2500", "3000", "3500", "4000"}));
  EXPECT_EQ(labelsOf(niceTicks(0, 3e-6, Scale::Linear)), (Labels{"0", "5e-7", "1e-6", "1.5e-6", "2e-6", "2.5e-6", "3e-6"}));
  EXPECT_THROW(niceTicks(1, 1, Scale::Linear), mscale::UsageError);
  EXPECT_THROW(niceTicks(0, NAN, Scale::Linear), mscale::UsageError);
}

TEST(Ticks, LogAxesLabelDecadesOrOneTwoFive) {
  // 1.2 decades (the scales of an analyze run): 1, 2, 5 x 10^k labelled, the other integers minor.
  const auto t = niceTicks(0.0067, 0.1, Scale::Log);
  EXPECT_EQ(labelsOf(t), (Labels{"0.01", "0.02", "0.05", "0.1"}));
  EXPECT_EQ(minorCount(t), 3u + 6u);  // 0.007..0.009 and 0.03, 0.04, 0.06..0.09
  // Six decades: every decade labelled, 2..9 minor.
  const auto w = niceTicks(1e-3, 1e3, Scale::Log);
  EXPECT_EQ(labelsOf(w), (Labels{"0.001", "0.01", "0.1", "1", "10", "100", "1000"}));
  EXPECT_EQ(minorCount(w), 6u * 8u);
  // Sixteen decades: every third decade labelled, the others minor, no 2..9.
  const auto v = niceTicks(1e-8, 1e8, Scale::Log);
  EXPECT_EQ(labelsOf(v), (Labels{"1e-6", "0.001", "1", "1000", "1e6"}));
  EXPECT_EQ(v.size(), 17u);
  // Less than a factor 2: the integers, then linear steps.
  EXPECT_EQ(labelsOf(niceTicks(3.5, 6.5, Scale::Log)), (Labels{"4", "5", "6"}));
  EXPECT_EQ(labelsOf(niceTicks(2.02, 2.5, Scale::Log)), (Labels{"2.1", "2.2", "2.3", "2.4", "2.5"}));
  EXPECT_THROW(niceTicks(0, 1, Scale::Log), mscale::UsageError);
}

TEST(Ticks, NumbersAreShortAndNeighboursDiffer) {
  EXPECT_EQ(formatNumber(0.036312), "0.0363");
  EXPECT_EQ(formatNumber(12345.0), "1.23e4");
  EXPECT_EQ(formatNumber(3e-5, 2), "3e-5");
  EXPECT_EQ(formatTick(-1e-17, 0.02), "0.00");  // rounding noise is not "-0.00"
  EXPECT_EQ(formatTick(150, 50), "150");
  EXPECT_EQ(formatTick(1.25e6, 5e4), "1.25e6");
}

TEST(Figure, FormatsAreChosenByTheExtension) {
  EXPECT_EQ(figureFormat("a/b.PNG"), Format::Png);
  EXPECT_EQ(figureFormat("b.svg"), Format::Svg);
  EXPECT_EQ(figureFormat("b.pdf"), Format::Pdf);
  for (const char* bad : {"b.gif", "b", "dir.png/b", "b.svgz"}) {
    try {
      figureFormat(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(".png, .svg or .pdf"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

namespace {
/// A red bar over x in [2, 4], y in [0, 1] on a linear axis 0..10 x 0..2, and a blue square
/// marker at the geometric middle of a log axis.
void drawTestFigure(Figure& f) {
  Axes& ax = f.axes({50, 40, 350, 240}, {0, 10, Scale::Linear, "x axis (m)", {}}, {0, 2, Scale::Linear, "y axis", {}});
  ax.rect(2, 4, 0, 1, hex(0xff0000));
  Axes& lg = f.axes({50, 300, 350, 380}, {0.01, 1, Scale::Log, "t (log)", {}}, {0, 1, Scale::Linear, "", {}});
  lg.markers({0.1}, {0.5}, Marker::Square, 10, hex(0x0000ff));
  f.text(50, 20, "Test figure: βₗ and ν", Font{12, {}, true, HAlign::Left, VAlign::Baseline, 0});
  f.legend(250, 50, {{LegendEntry::Kind::Patch, "red bar", hex(0xff0000), {{}, 0, {}}},
                     {LegendEntry::Kind::Line, "a dashed line", {}, {hex(0x000000), 1, {4, 2}}}});
}
}  // namespace

TEST(Figure, DataCoordinatesLandOnTheirPixels) {
  const auto dir = test::tempDir("plot");
  Figure f(400, 420, "pixels");
  drawTestFigure(f);
  f.save(dir + "/f.png");
  const auto png = test::readPng(dir + "/f.png");
  ASSERT_TRUE(png.error.empty()) << png.error;
  ASSERT_EQ(png.width, 400);
  ASSERT_EQ(png.height, 420);
  EXPECT_FALSE(png.uniform());
  auto at = [&](double x, double y) { return png.pixels[size_t(std::floor(y)) * 400 + size_t(std::floor(x))]; };
  // x = 3 of 0..10 over 50..350 is 140; y = 0.5 of 0..2 over 240..40 is 190.
  EXPECT_EQ(at(140, 190), 0xff0000u);
  EXPECT_EQ(at(50 + 0.5 * 300 - 20, 190), 0xffffffu);  // x = 4.33: right of the bar
  EXPECT_EQ(at(140, 240 - 0.5 * 200 - 10), 0xffffffu);  // y = 1.1: above the bar
  // The log axis puts 0.1, the geometric middle of 0.01..1, at the middle: (200, 340).
  EXPECT_EQ(at(200, 340), 0x0000ffu);
  EXPECT_EQ(at(200 + 30, 340), 0xffffffu);
  // The frame of the first axes, 1 unit wide on x = 50, half covers pixel 50: grey, not white.
  EXPECT_LE(at(50, 100) & 0xff, 0x80u);
}

TEST(Figure, SvgIsWellFormedAndCarriesEveryLabelItDraws) {
  const auto dir = test::tempDir("plot");
  Figure f(400, 420, "Test <figure> & labels");
  drawTestFigure(f);
  f.save(dir + "/f.svg");
  const auto svg = test::readSvg(dir + "/f.svg");
  ASSERT_TRUE(svg.error.empty()) << svg.error;
  EXPECT_EQ(svg.root, "svg");
  EXPECT_EQ(svg.width, 400);
  EXPECT_EQ(svg.height, 420);
  EXPECT_EQ(svg.title, "Test <figure> & labels");
  // The labels: tick labels of both axes, axis labels, the legend, the text.
  for (const char* l : {"Test figure: βₗ and ν", "x axis (m)", "y axis", "t (log)", "red bar", "a dashed line", "0", "10",
                        "0.0", "2.0", "0.01", "0.1", "1"})
    EXPECT_NE(std::find(svg.desc.begin(), svg.desc.end(), l), svg.desc.end()) << l;
  size_t points = 0;
  for (const auto& l : svg.desc) points += test::codePoints(l);
  EXPECT_EQ(svg.glyphUses, points);
  for (const auto& l : svg.desc) EXPECT_EQ(missingGlyphs(l), 0u) << l;
}

TEST(Figure, PdfHasThePageSizeAndMissingGlyphsAreFound) {
  const auto dir = test::tempDir("plot");
  Figure f(400, 420, "pdf");
  drawTestFigure(f);
  f.save(dir + "/f.pdf");
  const auto pdf = test::readPdf(dir + "/f.pdf");
  ASSERT_TRUE(pdf.error.empty()) << pdf.error;
  EXPECT_EQ(pdf.width, 400);
  EXPECT_EQ(pdf.height, 420);
  // The check the figures' tests rely on: DejaVu Sans has Greek and subscripts, not Han.
  EXPECT_EQ(missingGlyphs("αₖ = sₖ / sₖ₋₁, median ν, × … −"), 0u);
  EXPECT_EQ(missingGlyphs("漢字 x"), 2u);
}

TEST(Figure, AFailedSaveLeavesNoFile) {
  const auto dir = test::tempDir("plot");
  Figure f(100, 100, "t");
  f.text(10, 50, "x");
  EXPECT_THROW(f.save(dir + "/missing-folder/f.png"), IoError);
  EXPECT_THROW(f.save(dir + "/f.jpg"), UsageError);
  EXPECT_FALSE(test::fileExists(dir + "/f.jpg"));
  f.save(dir + "/f.png");
  EXPECT_TRUE(test::fileExists(dir + "/f.png"));
  // Nothing but the figure: no temporary left beside it.
  EXPECT_EQ(std::system(("test $(ls -A '" + dir + "' | wc -l) -eq 1").c_str()), 0);
}
