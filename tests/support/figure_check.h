// Reading figures back in tests: PNG pixels through cairo, SVG through libxml2 (a real XML
// parser), the PDF's header, page box and trailer.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mscale::test {

struct Png {
  std::string error;  // empty when the file decoded
  int width = 0, height = 0;
  std::vector<uint32_t> pixels;  // 0xRRGGBB, row-major
  bool uniform() const;
  size_t count(uint32_t rgb) const;
};
Png readPng(const std::string& path);

/// cairo draws text as glyph outlines: <symbol id="glyphF-G"> defined once, one
/// <use xlink:href="#glyphF-G"> per character drawn; G = 0 is the font's missing-glyph box.
struct Svg {
  std::string error;  // the parser's message when the file is not well-formed XML
  std::string root;   // name of the root element
  double width = 0, height = 0;  // the root's width and height attributes, in points
  std::string title;
  std::vector<std::string> desc;  // the <desc> text, one entry per line
  size_t glyphUses = 0, missingGlyphUses = 0;
};
Svg readSvg(const std::string& path);

struct Pdf {
  std::string error;
  double width = 0, height = 0;  // the first /MediaBox
};
Pdf readPdf(const std::string& path);

/// Unicode code points in a UTF-8 string (cairo draws one glyph per code point).
size_t codePoints(const std::string& utf8);

/// GoogleTest expectations on a figure's labels: each of `expected` is among the texts it
/// lists, none of its texts falls back to the missing-glyph box, and it draws exactly one glyph
/// per character of its texts (a label listed but not drawn, or drawn but not listed, fails).
void expectLabelsDrawn(const Svg& svg, const std::vector<std::string>& expected);

}  // namespace mscale::test
