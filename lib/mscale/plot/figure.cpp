#include "mscale/plot/figure.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "mscale/core/error.h"
#include "mscale/io/scan_writer.h"

namespace mscale::plot {

Colour hex(uint32_t rgb, double alpha) {
  return {double((rgb >> 16) & 255) / 255, double((rgb >> 8) & 255) / 255, double(rgb & 255) / 255, alpha};
}

Colour categorical(size_t i) {
  static const uint32_t t10[10] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                   0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};
  return hex(t10[i % 10]);
}

Colour withAlpha(Colour c, double alpha) {
  c.a = alpha;
  return c;
}

struct Figure::Item {
  enum class Kind { Path, Circle, Text, Image };
  Kind kind = Kind::Path;
  std::vector<std::array<double, 2>> points;  // Path
  bool closed = false;
  double x = 0, y = 0, radius = 0;  // Circle centre and radius; Text anchor
  Colour fill;
  bool filled = false;
  Stroke stroke{{}, 0, {}};
  std::string text;
  Font font;
  Rect dest;  // Image
  int imageWidth = 0, imageHeight = 0;
  std::shared_ptr<const std::vector<uint8_t>> rgb;
};

namespace {

using Item = Figure::Item;

void setColour(cairo_t* cr, const Colour& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

/// Metrics independent of the surface: without hinting, text measured on the scratch surface
/// has the width it gets in the PNG, SVG and PDF alike.
void setFont(cairo_t* cr, const Font& f) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, f.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, f.size);
  cairo_font_options_t* o = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(o, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(o, CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, o);
  cairo_font_options_destroy(o);
}

/// A context on a 1 x 1 image for measuring text.
struct Scratch {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
  cairo_t* cr = cairo_create(s);
  ~Scratch() {
    cairo_destroy(cr);
    cairo_surface_destroy(s);
  }
};

double measure(cairo_t* cr, const std::string& s, const Font& f) {
  setFont(cr, f);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

void drawStroke(cairo_t* cr, const Stroke& s) {
  if (!(s.width > 0)) return;
  setColour(cr, s.colour);
  cairo_set_line_width(cr, s.width);
  cairo_set_dash(cr, s.dash.data(), int(s.dash.size()), 0);
  cairo_stroke_preserve(cr);
}

void drawText(cairo_t* cr, const Item& it, std::vector<std::string>* labels) {
  if (it.text.empty()) return;
  setFont(cr, it.font);
  cairo_text_extents_t e;
  cairo_text_extents(cr, it.text.c_str(), &e);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double dx = it.font.h == HAlign::Left ? 0 : it.font.h == HAlign::Centre ? -e.x_advance / 2 : -e.x_advance;
  // Vertical alignment on the font's ascent and descent, not the glyphs', so that labels in a row
  // share a baseline whatever their letters.
  const double dy = it.font.v == VAlign::Top ? fe.ascent
                    : it.font.v == VAlign::Middle ? (fe.ascent - fe.descent) / 2
                    : it.font.v == VAlign::Bottom ? -fe.descent
                                                  : 0;
  cairo_save(cr);
  cairo_translate(cr, it.x, it.y);
  cairo_rotate(cr, -it.font.angle * M_PI / 180);
  if (it.font.background.a > 0) {
    setColour(cr, it.font.background);
    cairo_rectangle(cr, dx - 2, dy - fe.ascent - 1, e.x_advance + 4, fe.ascent + fe.descent + 2);
    cairo_fill(cr);
  }
  cairo_move_to(cr, dx, dy);
  setColour(cr, it.font.colour);
  cairo_show_text(cr, it.text.c_str());
  cairo_restore(cr);
  if (labels) labels->push_back(it.text);
}

void drawImage(cairo_t* cr, const Item& it) {
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, it.imageWidth, it.imageHeight);
  cairo_surface_flush(img);
  unsigned char* data = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  for (int y = 0; y < it.imageHeight; ++y) {
    auto* row = reinterpret_cast<uint32_t*>(data + size_t(y) * size_t(stride));
    for (int x = 0; x < it.imageWidth; ++x) {
      const uint8_t* p = &(*it.rgb)[3 * (size_t(y) * size_t(it.imageWidth) + size_t(x))];
      row[x] = (uint32_t(p[0]) << 16) | (uint32_t(p[1]) << 8) | uint32_t(p[2]);
    }
  }
  cairo_surface_mark_dirty(img);
  cairo_save(cr);
  cairo_translate(cr, it.dest.x0, it.dest.y0);
  cairo_scale(cr, it.dest.width() / it.imageWidth, it.dest.height() / it.imageHeight);
  cairo_set_source_surface(cr, img, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(img);
}

void draw(cairo_t* cr, const Item& it, std::vector<std::string>* labels) {
  switch (it.kind) {
    case Item::Kind::Text:
      drawText(cr, it, labels);
      return;
    case Item::Kind::Image:
      drawImage(cr, it);
      return;
    case Item::Kind::Circle:
      cairo_new_path(cr);
      cairo_arc(cr, it.x, it.y, it.radius, 0, 2 * M_PI);
      cairo_close_path(cr);
      break;
    case Item::Kind::Path:
      if (it.points.size() < 2) return;
      cairo_new_path(cr);
      cairo_move_to(cr, it.points[0][0], it.points[0][1]);
      for (size_t i = 1; i < it.points.size(); ++i) cairo_line_to(cr, it.points[i][0], it.points[i][1]);
      if (it.closed) cairo_close_path(cr);
      break;
  }
  if (it.filled) {
    setColour(cr, it.fill);
    cairo_fill_preserve(cr);
  }
  drawStroke(cr, it.stroke);
  cairo_new_path(cr);
}

Item textItem(double x, double y, const std::string& s, const Font& f) {
  Item it;
  it.kind = Item::Kind::Text;
  it.x = x, it.y = y, it.text = s, it.font = f;
  return it;
}

Item pathItem(std::vector<std::array<double, 2>> pts, bool closed, const Colour* fill, const Stroke& s) {
  Item it;
  it.points = std::move(pts);
  it.closed = closed;
  if (fill) it.fill = *fill, it.filled = true;
  it.stroke = s;
  return it;
}

std::string lower(std::string s) {
  for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

cairo_status_t appendTo(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

// --- Axes ---

Axes::Axes(Figure& fig, size_t index, const Rect& box, const Axis& x, const Axis& y)
    : fig_(&fig), index_(index), box_(box), x_(x), y_(y) {
  for (const Axis* a : {&x_, &y_}) {
    if (!(std::isfinite(a->lo) && std::isfinite(a->hi) && a->lo < a->hi))
      throw UsageError("Axes: an axis needs finite lo < hi");
    if (a->scale == Scale::Log && !(a->lo > 0)) throw UsageError("Axes: a log axis needs lo > 0");
  }
}

void Axes::setRight(const Axis& y) {
  if (!(std::isfinite(y.lo) && std::isfinite(y.hi) && y.lo < y.hi)) throw UsageError("Axes: right axis range");
  right_ = y;
  hasRight_ = true;
}

void Axes::setTop(const std::string& label, double factor) {
  if (!(factor > 0)) throw UsageError("Axes: top axis factor must be > 0");
  topLabel_ = label;
  topFactor_ = factor;
}

namespace {
double fraction(const Axis& a, double v) {
  if (a.scale == Scale::Log) return (std::log(v) - std::log(a.lo)) / (std::log(a.hi) - std::log(a.lo));
  return (v - a.lo) / (a.hi - a.lo);
}
}  // namespace

double Axes::px(double x) const { return box_.x0 + fraction(x_, x) * box_.width(); }

double Axes::py(double y, YSide side) const {
  return box_.y1 - fraction(side == YSide::Right ? right_ : y_, y) * box_.height();
}

void Axes::line(const std::vector<double>& x, const std::vector<double>& y, const Stroke& s, YSide side) {
  // NaN breaks the line: one polyline per finite run.
  std::vector<std::array<double, 2>> run;
  auto flush = [&] {
    if (run.size() >= 2) fig_->add(index_, pathItem(run, false, nullptr, s));
    run.clear();
  };
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!(std::isfinite(x[i]) && std::isfinite(y[i]))) {
      flush();
      continue;
    }
    run.push_back({px(x[i]), py(y[i], side)});
  }
  flush();
}

void Axes::markers(const std::vector<double>& x, const std::vector<double>& y, Marker m, double size, Colour fill,
                   const Stroke& edge, YSide side) {
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!(std::isfinite(x[i]) && std::isfinite(y[i]))) continue;
    const double cx = px(x[i]), cy = py(y[i], side), h = size / 2;
    if (m == Marker::Circle) {
      Item it;
      it.kind = Item::Kind::Circle;
      it.x = cx, it.y = cy, it.radius = h, it.fill = fill, it.filled = true, it.stroke = edge;
      fig_->add(index_, it);
    } else if (m == Marker::Square) {
      fig_->add(index_, pathItem({{cx - h, cy - h}, {cx + h, cy - h}, {cx + h, cy + h}, {cx - h, cy + h}}, true, &fill, edge));
    } else {
      fig_->add(index_, pathItem({{cx, cy - h}, {cx + h, cy}, {cx, cy + h}, {cx - h, cy}}, true, &fill, edge));
    }
  }
}

void Axes::rect(double x0, double x1, double y0, double y1, Colour fill, YSide side) {
  const double a = px(x0), b = px(x1), c = py(y0, side), d = py(y1, side);
  fig_->add(index_, pathItem({{a, c}, {b, c}, {b, d}, {a, d}}, true, &fill, {{}, 0, {}}));
}

void Axes::xSpan(double x0, double x1, Colour fill) {
  const double a = px(x0), b = px(x1);
  fig_->add(index_, pathItem({{a, box_.y0}, {b, box_.y0}, {b, box_.y1}, {a, box_.y1}}, true, &fill, {{}, 0, {}}));
}

void Axes::vline(double x, const Stroke& s) {
  const double a = px(x);
  fig_->add(index_, pathItem({{a, box_.y0}, {a, box_.y1}}, false, nullptr, s));
}

void Axes::hline(double y, const Stroke& s, YSide side) {
  const double b = py(y, side);
  fig_->add(index_, pathItem({{box_.x0, b}, {box_.x1, b}}, false, nullptr, s));
}

void Axes::text(double x, double y, const std::string& s, const Font& f, double dx, double dy, YSide side) {
  // Not clipped: a label may sit on the frame. Added at figure level, after this axes.
  fig_->items_.push_back(textItem(px(x) + dx, py(y, side) + dy, s, f));
}

// --- Figure ---

Figure::Figure(double width, double height, std::string title) : width_(width), height_(height), title_(std::move(title)) {
  if (!(width >= 1 && height >= 1 && width <= 20000 && height <= 20000))
    throw UsageError("Figure: size must be in [1, 20000]");
}

Figure::~Figure() = default;

Axes& Figure::axes(const Rect& box, const Axis& x, const Axis& y) {
  axes_.push_back(Axes(*this, axes_.size(), box, x, y));
  axesItems_.emplace_back();
  axesOrder_.push_back(items_.size());
  return axes_.back();
}

void Figure::add(size_t axes, Item item) { axesItems_[axes].push_back(std::move(item)); }

void Figure::text(double x, double y, const std::string& s, const Font& f) { items_.push_back(textItem(x, y, s, f)); }

void Figure::rect(const Rect& r, Colour fill, const Stroke& edge) {
  items_.push_back(pathItem({{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}}, true, &fill, edge));
}

void Figure::polyline(const std::vector<std::array<double, 2>>& points, const Stroke& s) {
  items_.push_back(pathItem(points, false, nullptr, s));
}

void Figure::image(int width, int height, const std::vector<uint8_t>& rgb, const Rect& dest) {
  if (width <= 0 || height <= 0 || rgb.size() != size_t(width) * size_t(height) * 3)
    throw UsageError("Figure::image: the image is not width x height x 3");
  Item it;
  it.kind = Item::Kind::Image;
  it.imageWidth = width, it.imageHeight = height, it.dest = dest;
  it.rgb = std::make_shared<const std::vector<uint8_t>>(rgb);
  items_.push_back(std::move(it));
}

double Figure::textWidth(const std::string& s, const Font& f) const {
  Scratch sc;
  return measure(sc.cr, s, f);
}

namespace {
constexpr double kSwatch = 22, kGap = 6, kPad = 6, kColumnGap = 16;
double rowHeight(const Font& f) { return f.size * 1.5; }
}  // namespace

Rect Figure::legendBox(double x, double y, const std::vector<LegendEntry>& entries, const Font& f, int columns) const {
  columns = std::max(1, columns);
  const size_t rows = (entries.size() + size_t(columns) - 1) / size_t(columns);
  std::vector<double> colWidth(size_t(columns), 0.0);
  Scratch sc;
  for (size_t i = 0; i < entries.size(); ++i)
    colWidth[i % size_t(columns)] = std::max(colWidth[i % size_t(columns)], kSwatch + kGap + measure(sc.cr, entries[i].label, f));
  double w = 2 * kPad + kColumnGap * (columns - 1);
  for (double c : colWidth) w += c;
  return {x, y, x + w, y + 2 * kPad + double(rows) * rowHeight(f)};
}

Rect Figure::legend(double x, double y, const std::vector<LegendEntry>& entries, const Font& f, int columns) {
  columns = std::max(1, columns);
  const Rect box = legendBox(x, y, entries, f, columns);
  rect(box, hex(0xffffff, 0.9), {hex(0xa0a0a0), 0.8, {}});
  std::vector<double> colX(size_t(columns), box.x0 + kPad);
  {
    Scratch sc;
    std::vector<double> colWidth(size_t(columns), 0.0);
    for (size_t i = 0; i < entries.size(); ++i)
      colWidth[i % size_t(columns)] = std::max(colWidth[i % size_t(columns)], kSwatch + kGap + measure(sc.cr, entries[i].label, f));
    for (size_t c = 1; c < size_t(columns); ++c) colX[c] = colX[c - 1] + colWidth[c - 1] + kColumnGap;
  }
  const double rh = rowHeight(f);
  for (size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double x0 = colX[i % size_t(columns)], cy = box.y0 + kPad + (double(i / size_t(columns)) + 0.5) * rh;
    switch (e.kind) {
      case LegendEntry::Kind::Line:
        polyline({{x0, cy}, {x0 + kSwatch, cy}}, e.stroke);
        break;
      case LegendEntry::Kind::Patch:
        rect({x0 + 2, cy - f.size * 0.45, x0 + kSwatch - 2, cy + f.size * 0.45}, e.colour, e.stroke);
        break;
      case LegendEntry::Kind::Marker: {
        if (e.stroke.width > 0 && e.stroke.dash.empty()) polyline({{x0, cy}, {x0 + kSwatch, cy}}, e.stroke);
        Item it;
        it.kind = Item::Kind::Circle;
        it.x = x0 + kSwatch / 2, it.y = cy, it.radius = f.size * 0.3, it.fill = e.colour, it.filled = true;
        items_.push_back(it);
        break;
      }
    }
    Font lf = f;
    lf.h = HAlign::Left, lf.v = VAlign::Middle;
    text(x0 + kSwatch + kGap, cy, e.label, lf);
  }
  return box;
}

// --- rendering ---

namespace {

/// The frame, ticks, tick labels and axis labels of one axes.
void decorate(cairo_t* cr, const Rect& b, const Axis& x, const Axis& y, const Axis* right, const std::string& topLabel,
              double topFactor, std::vector<std::string>* labels) {
  const Font tickFont{9.5, {}, false, HAlign::Centre, VAlign::Top, 0};
  const Font labelFont{11, {}, false, HAlign::Centre, VAlign::Top, 0};
  const double tick = 4, minor = 2.2;
  auto seg = [&](double x0, double y0, double x1, double y1) {
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
  };
  auto stroke = [&](double w) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, w);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_stroke(cr);
  };
  cairo_rectangle(cr, b.x0, b.y0, b.width(), b.height());
  stroke(1);
  auto ticksOf = [](const Axis& a) { return a.ticks.empty() ? niceTicks(a.lo, a.hi, a.scale) : a.ticks; };
  // Bottom.
  double maxTickWidth = 0;
  for (const Tick& t : ticksOf(x)) {
    const double px = b.x0 + fraction(x, t.value) * b.width();
    seg(px, b.y1, px, b.y1 + (t.label.empty() ? minor : tick));
    stroke(0.8);
    if (!t.label.empty()) drawText(cr, textItem(px, b.y1 + tick + 2, t.label, tickFont), labels);
  }
  if (!x.label.empty()) drawText(cr, textItem((b.x0 + b.x1) / 2, b.y1 + tick + 4 + 1.4 * tickFont.size, x.label, labelFont), labels);
  // Top: the same positions labelled in the second scale.
  if (topFactor > 0) {
    Axis top = x;
    top.lo *= topFactor, top.hi *= topFactor, top.ticks.clear();
    Font f = tickFont;
    f.v = VAlign::Bottom;
    for (const Tick& t : niceTicks(top.lo, top.hi, top.scale)) {
      const double px = b.x0 + fraction(top, t.value) * b.width();
      seg(px, b.y0, px, b.y0 - (t.label.empty() ? minor : tick));
      stroke(0.8);
      if (!t.label.empty()) drawText(cr, textItem(px, b.y0 - tick - 2, t.label, f), labels);
    }
    Font lf = labelFont;
    lf.v = VAlign::Bottom;
    drawText(cr, textItem((b.x0 + b.x1) / 2, b.y0 - tick - 4 - 1.4 * tickFont.size, topLabel, lf), labels);
  }
  // Left and right: labels beside the ticks, the axis label rotated beyond the widest.
  auto side = [&](const Axis& a, bool isRight) {
    const double edge = isRight ? b.x1 : b.x0, dir = isRight ? 1 : -1;
    Font f = tickFont;
    f.h = isRight ? HAlign::Left : HAlign::Right;
    f.v = VAlign::Middle;
    maxTickWidth = 0;
    for (const Tick& t : ticksOf(a)) {
      const double py = b.y1 - fraction(a, t.value) * b.height();
      seg(edge, py, edge + dir * (t.label.empty() ? minor : tick), py);
      stroke(0.8);
      if (t.label.empty()) continue;
      drawText(cr, textItem(edge + dir * (tick + 2), py, t.label, f), labels);
      maxTickWidth = std::max(maxTickWidth, measure(cr, t.label, f));
    }
    if (a.label.empty()) return;
    Font lf = labelFont;
    lf.angle = isRight ? -90 : 90;
    lf.v = VAlign::Bottom;
    drawText(cr, textItem(edge + dir * (tick + 6 + maxTickWidth), (b.y0 + b.y1) / 2, a.label, lf), labels);
  };
  side(y, false);
  if (right) side(*right, true);
}

}  // namespace

size_t missingGlyphs(const std::string& text, const Font& f) {
  Scratch sc;
  setFont(sc.cr, f);
  cairo_glyph_t* glyphs = nullptr;
  int n = 0;
  if (cairo_scaled_font_text_to_glyphs(cairo_get_scaled_font(sc.cr), 0, 0, text.c_str(), int(text.size()), &glyphs, &n, nullptr,
                                       nullptr, nullptr) != CAIRO_STATUS_SUCCESS)
    throw UsageError("missingGlyphs: not UTF-8");
  size_t missing = 0;
  for (int i = 0; i < n; ++i) missing += glyphs[i].index == 0;
  cairo_glyph_free(glyphs);
  return missing;
}

Format figureFormat(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  const std::string ext = dot == std::string::npos || (slash != std::string::npos && dot < slash) ? "" : lower(path.substr(dot + 1));
  if (ext == "png") return Format::Png;
  if (ext == "svg") return Format::Svg;
  if (ext == "pdf") return Format::Pdf;
  throw UsageError(path + ": a figure is written as .png, .svg or .pdf (chosen by the extension)");
}

void Figure::save(const std::string& path) const {
  const Format format = figureFormat(path);
  std::string bytes;
  std::vector<std::string> labels;
  cairo_surface_t* surface = nullptr;
  switch (format) {
    case Format::Png:
      surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, int(std::ceil(width_)), int(std::ceil(height_)));
      break;
    case Format::Svg:
      surface = cairo_svg_surface_create_for_stream(appendTo, &bytes, width_, height_);
      break;
    case Format::Pdf:
      surface = cairo_pdf_surface_create_for_stream(appendTo, &bytes, width_, height_);
      cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE, title_.c_str());
      cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "mscale");
      break;
  }
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  size_t next = 0;
  auto drawAxes = [&](size_t a) {
    const Axes& ax = axes_[a];
    cairo_save(cr);
    cairo_rectangle(cr, ax.box_.x0, ax.box_.y0, ax.box_.width(), ax.box_.height());
    cairo_clip(cr);
    for (const Item& it : axesItems_[a]) draw(cr, it, &labels);
    cairo_restore(cr);
    decorate(cr, ax.box_, ax.x_, ax.y_, ax.hasRight_ ? &ax.right_ : nullptr, ax.topLabel_, ax.topFactor_, &labels);
  };
  for (size_t i = 0; i <= items_.size(); ++i) {
    while (next < axes_.size() && axesOrder_[next] == i) drawAxes(next++);
    if (i < items_.size()) draw(cr, items_[i], &labels);
  }
  cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  if (format == Format::Png && status == CAIRO_STATUS_SUCCESS)
    status = cairo_surface_write_to_png_stream(surface, appendTo, &bytes);
  cairo_surface_finish(surface);
  if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) throw IoError(path, std::string("cannot draw the figure: ") + cairo_status_to_string(status));
  if (format == Format::Svg) {
    // After the root element's start tag: <title> and <desc> must be its first children.
    const size_t root = bytes.find("<svg"), end = root == std::string::npos ? root : bytes.find('>', root);
    if (end == std::string::npos) throw IoError(path, "cairo wrote no <svg> element");
    std::string meta = "\n<title>" + xmlEscape(title_) + "</title>\n<desc>";
    for (size_t i = 0; i < labels.size(); ++i) meta += (i ? "\n" : "") + xmlEscape(labels[i]);
    meta += "</desc>";
    bytes.insert(end + 1, meta);
  }
  io::AtomicFile out(path);
  FILE* f = std::fopen(out.tempPath().c_str(), "wb");
  bool ok = f && std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const int err = errno;
  if (f) ok = std::fclose(f) == 0 && ok;
  if (!ok) throw IoError(path, std::string("cannot write the figure: ") + std::strerror(f ? errno : err));
  out.commit();
}

}  // namespace mscale::plot
