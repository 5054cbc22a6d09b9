#pragma once
/// A small inline-SVG plot for the self-contained HTML reports: one data rectangle with ticked,
/// labelled axes (labels carry their units), a title, a legend, and primitives in data
/// coordinates (polylines, confidence bands, points, bars, cells, vertical markers). No
/// scripts, no external references: the output is an <svg> element to paste into HTML.
#include <string>
#include <vector>

namespace gaitproof {

struct PlotAxis {
  double lo{0.0};
  double hi{1.0};
  std::string label;  ///< with the unit, e.g. "push impulse |J| (N·s)"
};

/// Round tick positions covering [lo, hi] (about `target` of them, steps 1, 2, 2.5, 5 × 10^k).
std::vector<double> NiceTicks(double lo, double hi, int target = 6);
/// [lo, hi] widened to include every finite value of `v` (with a margin); a degenerate range is
/// widened symmetrically so that an axis always has extent.
void ExpandToFit(const std::vector<double>& v, double* lo, double* hi, double margin_fraction = 0.05);

class SvgPlot {
 public:
  SvgPlot(std::string title, PlotAxis x, PlotAxis y, int width_px = 560, int height_px = 340);

  /// Makes one data unit the same length on both axes by widening the shorter range.
  void EqualAspect();

  void Line(const std::vector<double>& x, const std::vector<double>& y, const std::string& color,
            const std::string& legend = "", double width_px = 1.6, const std::string& dash = "");
  /// A filled band between lo(x) and hi(x).
  void Band(const std::vector<double>& x, const std::vector<double>& lo,
            const std::vector<double>& hi, const std::string& color, const std::string& legend = "",
            double opacity = 0.25);
  void Points(const std::vector<double>& x, const std::vector<double>& y, const std::string& color,
              const std::string& legend = "", double radius_px = 3.0);
  /// "×" markers.
  void Crosses(const std::vector<double>& x, const std::vector<double>& y, const std::string& color,
               const std::string& legend = "", double size_px = 4.0);
  /// An axis-aligned rectangle in data coordinates with an optional hover title.
  void Rect(double x0, double y0, double x1, double y1, const std::string& fill,
            const std::string& stroke = "none", const std::string& hover = "", double opacity = 1.0);
  /// A closed polygon in data coordinates.
  void Polygon(const std::vector<double>& x, const std::vector<double>& y, const std::string& fill,
               const std::string& stroke, const std::string& legend = "", double opacity = 1.0);
  void VLine(double x, const std::string& color, const std::string& legend = "",
             const std::string& dash = "4 3");
  void HLine(double y, const std::string& color, const std::string& dash = "4 3");
  /// Text centred at a data point.
  void Label(double x, double y, const std::string& text, int size_px = 10,
             const std::string& color = "#333");
  /// A legend entry with no data of its own (e.g. for a colour scale); `kind` is "line",
  /// "dash", "band", "point" or "cross".
  void Legend(const std::string& text, const std::string& color, const std::string& kind) {
    AddLegend(text, color, kind);
  }
  /// A free note in the bottom-right corner.
  void Note(const std::string& text) { note_ = text; }
  /// Ticks of the x axis at whole numbers only (an axis of builds, of counts).
  void WholeNumberX() { whole_x_ = true; }

  /// The <svg> element, with role="img", an aria-label and a <title>.
  std::string Render() const;

 private:
  double Sx(double x) const;
  double Sy(double y) const;
  void AddLegend(const std::string& legend, const std::string& color, const std::string& kind);

  std::string title_;
  std::string note_;
  PlotAxis x_;
  PlotAxis y_;
  bool whole_x_{false};
  int width_;
  int height_;
  int left_{70};
  int right_{20};
  int top_{44};
  int bottom_{58};
  std::string body_;
  struct LegendEntry {
    std::string text;
    std::string color;
    std::string kind;  // "line", "band", "point", "cross", "dash"
  };
  std::vector<LegendEntry> legend_;
};

/// A colour on a white → dark red ramp for a fraction in [0, 1].
std::string RampColor(double fraction);

/// The style sheet shared by the HTML pages (report.html, nightly.html).
const char* PageCss();

}  // namespace gaitproof
