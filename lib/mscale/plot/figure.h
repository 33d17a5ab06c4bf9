// Figures drawn with cairo (issue 13 §3): a figure records its drawing once and replays it on a
// PNG, SVG or PDF surface chosen by the output's extension. No cairo type appears here.
#pragma once
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "mscale/plot/ticks.h"

namespace mscale::plot {

struct Colour {
  double r = 0, g = 0, b = 0, a = 1;
};
/// 0xRRGGBB.
Colour hex(uint32_t rgb, double alpha = 1);
/// Tableau's ten categorical colours, index modulo 10.
Colour categorical(size_t i);
Colour withAlpha(Colour c, double alpha);

/// A stroke of width 0 draws nothing.
struct Stroke {
  Colour colour;
  double width = 1;
  std::vector<double> dash;  // on, off lengths; empty: solid
};

enum class HAlign { Left, Centre, Right };
enum class VAlign { Top, Middle, Baseline, Bottom };
struct Font {
  double size = 11;
  Colour colour;
  bool bold = false;
  HAlign h = HAlign::Left;
  VAlign v = VAlign::Baseline;
  double angle = 0;  // degrees, counter-clockwise, about the anchor
  Colour background{1, 1, 1, 0};  // a box behind the text keeps it legible over lines; a = 0: none
};

struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // figure units (points; PNG pixels), y down
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
};

struct Axis {
  double lo = 0, hi = 1;
  Scale scale = Scale::Linear;
  std::string label;
  std::vector<Tick> ticks;  // empty: niceTicks(lo, hi, scale)
};

enum class Marker { Circle, Square, Diamond };

struct LegendEntry {
  enum class Kind { Line, Marker, Patch };
  Kind kind = Kind::Patch;
  std::string label;
  Colour colour;        // marker or patch fill
  Stroke stroke;        // line, or the patch's or marker's edge
  Marker marker = Marker::Circle;
};

enum class YSide { Left, Right };

class Figure;

/// A panel with data coordinates: x bottom (and optionally a second x scale on top), y left
/// (and optionally a second y on the right). Data items are clipped to the box; the frame,
/// ticks and axis labels are drawn over them, outside the box.
class Axes {
 public:
  /// A second y axis on the right, its own range and label.
  void setRight(const Axis& y);
  /// A second scale for the top edge over the same positions: top value = bottom value x factor
  /// (e.g. t in multiples of the point spacing); same scale type as the bottom axis.
  void setTop(const std::string& label, double factor);
  const Rect& box() const { return box_; }
  double px(double x) const;
  double py(double y, YSide side = YSide::Left) const;

  void line(const std::vector<double>& x, const std::vector<double>& y, const Stroke& s, YSide side = YSide::Left);
  void markers(const std::vector<double>& x, const std::vector<double>& y, Marker m, double size, Colour fill,
               const Stroke& edge = {{}, 0, {}}, YSide side = YSide::Left);
  void rect(double x0, double x1, double y0, double y1, Colour fill, YSide side = YSide::Left);
  /// Shades x0..x1 over the full height.
  void xSpan(double x0, double x1, Colour fill);
  void vline(double x, const Stroke& s);
  void hline(double y, const Stroke& s, YSide side = YSide::Left);
  /// Text anchored at a data point, shifted by (dx, dy) figure units; not clipped.
  void text(double x, double y, const std::string& s, const Font& f, double dx = 0, double dy = 0,
            YSide side = YSide::Left);

 private:
  friend class Figure;
  Axes(Figure& fig, size_t index, const Rect& box, const Axis& x, const Axis& y);
  Figure* fig_;
  size_t index_;
  Rect box_;
  Axis x_, y_, right_;
  bool hasRight_ = false;
  std::string topLabel_;
  double topFactor_ = 0;
};

class Figure {
 public:
  Figure(double width, double height, std::string title);
  ~Figure();
  Figure(const Figure&) = delete;
  Figure& operator=(const Figure&) = delete;

  double width() const { return width_; }
  double height() const { return height_; }
  const std::string& title() const { return title_; }

  Axes& axes(const Rect& box, const Axis& x, const Axis& y);
  void text(double x, double y, const std::string& s, const Font& f = {});
  void rect(const Rect& r, Colour fill, const Stroke& edge = {{}, 0, {}});
  void polyline(const std::vector<std::array<double, 2>>& points, const Stroke& s);
  /// An RGB image (3 bytes per pixel, row-major) scaled into `dest`.
  void image(int width, int height, const std::vector<uint8_t>& rgb, const Rect& dest);

  /// Width of a one-line text in figure units.
  double textWidth(const std::string& s, const Font& f) const;
  /// A framed legend with its top-left corner at (x, y), entries in `columns` columns (row by
  /// row); returns the box it takes. legendBox measures without drawing.
  Rect legend(double x, double y, const std::vector<LegendEntry>& entries, const Font& f = {}, int columns = 1);
  Rect legendBox(double x, double y, const std::vector<LegendEntry>& entries, const Font& f = {}, int columns = 1) const;

  /// Writes the figure as .png, .svg or .pdf by the extension (case-insensitive), under a
  /// temporary name renamed when complete. The SVG carries the title as <title> and every text
  /// it draws, one per line, in <desc> (cairo draws text as glyph outlines, so this is the text
  /// a reader, a search or a test can find); the PDF has the title in its metadata.
  /// UsageError for another extension, IoError when writing fails.
  void save(const std::string& path) const;

  struct Item;

 private:
  friend class Axes;
  void add(size_t axes, Item item);
  double width_, height_;
  std::string title_;
  std::deque<Axes> axes_;
  std::vector<Item> items_;                   // figure level, in drawing order
  std::vector<std::vector<Item>> axesItems_;  // per axes, clipped to its box
  std::vector<size_t> axesOrder_;             // items_ index before which each axes is drawn
};

/// Characters of `text` that the figures' font (DejaVu Sans) has no glyph for: they would be
/// drawn as boxes.
size_t missingGlyphs(const std::string& text, const Font& f = {});

enum class Format { Png, Svg, Pdf };
/// The format of a figure path by its extension; UsageError naming the path and the formats.
Format figureFormat(const std::string& path);

}  // namespace mscale::plot
