#include "support/figure_check.h"

#include <gtest/gtest.h>

#include <cairo.h>
#include <libxml/parser.h>
#include <libxml/tree.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "mscale/plot/figure.h"

namespace mscale::test {

bool Png::uniform() const {
  return std::all_of(pixels.begin(), pixels.end(), [&](uint32_t p) { return p == pixels.front(); });
}

size_t Png::count(uint32_t rgb) const { return size_t(std::count(pixels.begin(), pixels.end(), rgb)); }

Png readPng(const std::string& path) {
  Png out;
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    out.error = cairo_status_to_string(cairo_surface_status(s));
    cairo_surface_destroy(s);
    return out;
  }
  out.width = cairo_image_surface_get_width(s);
  out.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      uint32_t p;
      std::memcpy(&p, data + size_t(y) * size_t(stride) + 4 * size_t(x), 4);
      out.pixels.push_back(p & 0xffffff);  // RGB24 or ARGB32: the colour bits alike
    }
  cairo_surface_destroy(s);
  return out;
}

namespace {
std::string text(xmlNode* n) {
  xmlChar* c = xmlNodeGetContent(n);
  std::string s = c ? reinterpret_cast<const char*>(c) : "";
  xmlFree(c);
  return s;
}

std::string attribute(xmlNode* n, const char* name, const char* ns = nullptr) {
  xmlChar* c = ns ? xmlGetNsProp(n, reinterpret_cast<const xmlChar*>(name), reinterpret_cast<const xmlChar*>(ns))
                  : xmlGetProp(n, reinterpret_cast<const xmlChar*>(name));
  std::string s = c ? reinterpret_cast<const char*>(c) : "";
  xmlFree(c);
  return s;
}

void walk(xmlNode* n, Svg& out) {
  for (; n; n = n->next) {
    if (n->type != XML_ELEMENT_NODE) continue;
    const std::string name = reinterpret_cast<const char*>(n->name);
    if (name == "use") {
      const std::string href = attribute(n, "href", "http://www.w3.org/1999/xlink");
      if (href.rfind("#glyph", 0) == 0) {
        ++out.glyphUses;
        if (href.size() >= 2 && href.compare(href.size() - 2, 2, "-0") == 0) ++out.missingGlyphUses;
      }
    }
    walk(n->children, out);
  }
}
}  // namespace

Svg readSvg(const std::string& path) {
  Svg out;
  xmlDoc* doc = xmlReadFile(path.c_str(), nullptr, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
  if (!doc) {
    const xmlError* e = xmlGetLastError();
    out.error = e && e->message ? e->message : "not well-formed XML";
    return out;
  }
  xmlNode* root = xmlDocGetRootElement(doc);
  out.root = root ? reinterpret_cast<const char*>(root->name) : "";
  if (root) {
    out.width = std::atof(attribute(root, "width").c_str());
    out.height = std::atof(attribute(root, "height").c_str());
    for (xmlNode* c = root->children; c; c = c->next) {
      if (c->type != XML_ELEMENT_NODE) continue;
      const std::string name = reinterpret_cast<const char*>(c->name);
      if (name == "title") out.title = text(c);
      if (name == "desc") {
        std::istringstream lines(text(c));
        for (std::string l; std::getline(lines, l);) out.desc.push_back(l);
      }
    }
    walk(root->children, out);
  }
  xmlFreeDoc(doc);
  return out;
}

Pdf readPdf(const std::string& path) {
  Pdf out;
  std::ifstream f(path, std::ios::binary);
  const std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (s.rfind("%PDF-", 0) != 0) return out.error = "no %PDF- header", out;
  const size_t eof = s.rfind("%%EOF");
  if (eof == std::string::npos || s.find_first_not_of("\r\n", eof + 5) != std::string::npos)
    return out.error = "no %%EOF trailer at the end", out;
  const size_t box = s.find("/MediaBox");
  if (box == std::string::npos) return out.error = "no /MediaBox", out;
  double x0, y0;
  if (std::sscanf(s.c_str() + box, "/MediaBox [ %lf %lf %lf %lf", &x0, &y0, &out.width, &out.height) != 4)
    return out.error = "unreadable /MediaBox", out;
  return out;
}

size_t codePoints(const std::string& utf8) {
  return size_t(std::count_if(utf8.begin(), utf8.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xc0) != 0x80; }));
}

void expectLabelsDrawn(const Svg& svg, const std::vector<std::string>& expected) {
  for (const auto& l : expected) EXPECT_NE(std::find(svg.desc.begin(), svg.desc.end(), l), svg.desc.end()) << l;
  size_t points = 0;
  for (const auto& l : svg.desc) {
    points += codePoints(l);
    EXPECT_EQ(plot::missingGlyphs(l), 0u) << l;
  }
  EXPECT_EQ(svg.glyphUses, points);
}

}  // namespace mscale::test
