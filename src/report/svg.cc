#include "report/svg.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report/io.h"

namespace gaitproof {

namespace {

std::string Px(double v) { return FormatF(v, 1); }

std::string TickText(double v, double step) {
  if (std::fabs(v) < 1e-9 * std::max(1.0, std::fabs(step))) return "0";
  return FormatG(v, 4);
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * decade;
  for (double m : {1.0, 2.0, 2.5, 5.0})
    if (m * decade >= raw) {
      step = m * decade;
      break;
    }
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (int i = 0; i < 1000; ++i) {
    const double t = first + step * i;
    if (t > hi + 1e-9 * step) break;
    ticks.push_back(t);
  }
  return ticks;
}

void ExpandToFit(const std::vector<double>& v, double* lo, double* hi, double margin_fraction) {
  bool any = false;
  double a = *lo, b = *hi;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    if (!any && !(a <= b)) {
      a = x;
      b = x;
    }
    a = std::min(a, x);
    b = std::max(b, x);
    any = true;
  }
  if (!std::isfinite(a) || !std::isfinite(b)) {
    a = 0.0;
    b = 1.0;
  }
  double span = b - a;
  if (!(span > 0.0)) {
    const double pad = std::max(1e-3, std::fabs(a) * 0.1);
    a -= pad;
    b += pad;
    span = b - a;
  }
  *lo = a - margin_fraction * span;
  *hi = b + margin_fraction * span;
}

SvgPlot::SvgPlot(std::string title, PlotAxis x, PlotAxis y, int width_px, int height_px)
    : title_(std::move(title)), x_(std::move(x)), y_(std::move(y)), width_(width_px), height_(height_px) {
  if (!(x_.hi > x_.lo)) x_.hi = x_.lo + 1.0;
  if (!(y_.hi > y_.lo)) y_.hi = y_.lo + 1.0;
}

void SvgPlot::EqualAspect() {
  const double pw = width_ - left_ - right_;
  const double ph = height_ - top_ - bottom_;
  const double sx = (x_.hi - x_.lo) / pw;  // data units per pixel
  const double sy = (y_.hi - y_.lo) / ph;
  if (sx > sy) {
    const double c = 0.5 * (y_.lo + y_.hi);
    y_.lo = c - 0.5 * sx * ph;
    y_.hi = c + 0.5 * sx * ph;
  } else {
    const double c = 0.5 * (x_.lo + x_.hi);
    x_.lo = c - 0.5 * sy * pw;
    x_.hi = c + 0.5 * sy * pw;
  }
}

double SvgPlot::Sx(double x) const {
  return (x - x_.lo) / (x_.hi - x_.lo) * (width_ - left_ - right_);
}
double SvgPlot::Sy(double y) const {
  return (1.0 - (y - y_.lo) / (y_.hi - y_.lo)) * (height_ - top_ - bottom_);
}

void SvgPlot::AddLegend(const std::string& legend, const std::string& color, const std::string& kind) {
  if (legend.empty()) return;
  for (const auto& e : legend_)
    if (e.text == legend) return;
  legend_.push_back({legend, color, kind});
}

void SvgPlot::Line(const std::vector<double>& x, const std::vector<double>& y,
                   const std::string& color, const std::string& legend, double width_px,
                   const std::string& dash) {
  std::ostringstream os;
  std::string points;
  auto flush = [&]() {
    if (points.empty()) return;
    os << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"" << width_px << "\""
       << (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") << " points=\"" << points
       << "\"/>";
    points.clear();
  };
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      flush();  // a gap in the data is a gap in the line
      continue;
    }
    points += Px(Sx(x[i])) + "," + Px(Sy(y[i])) + " ";
  }
  flush();
  body_ += os.str();
  AddLegend(legend, color, dash.empty() ? "line" : "dash");
}

void SvgPlot::Band(const std::vector<double>& x, const std::vector<double>& lo,
                   const std::vector<double>& hi, const std::string& color,
                   const std::string& legend, double opacity) {
  std::string points;
  const std::size_t n = std::min({x.size(), lo.size(), hi.size()});
  for (std::size_t i = 0; i < n; ++i) points += Px(Sx(x[i])) + "," + Px(Sy(hi[i])) + " ";
  for (std::size_t i = n; i-- > 0;) points += Px(Sx(x[i])) + "," + Px(Sy(lo[i])) + " ";
  if (n == 0) return;
  body_ += "<polygon fill=\"" + color + "\" fill-opacity=\"" + FormatG(opacity, 3) +
           "\" stroke=\"none\" points=\"" + points + "\"/>";
  AddLegend(legend, color, "band");
}

void SvgPlot::Points(const std::vector<double>& x, const std::vector<double>& y,
                     const std::string& color, const std::string& legend, double radius_px) {
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    body_ += "<circle cx=\"" + Px(Sx(x[i])) + "\" cy=\"" + Px(Sy(y[i])) + "\" r=\"" +
             FormatG(radius_px, 3) + "\" fill=\"" + color + "\"/>";
  }
  AddLegend(legend, color, "point");
}

void SvgPlot::Crosses(const std::vector<double>& x, const std::vector<double>& y,
                      const std::string& color, const std::string& legend, double size_px) {
  std::string d;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    const double cx = Sx(x[i]), cy = Sy(y[i]);
    d += "M" + Px(cx - size_px) + " " + Px(cy - size_px) + "L" + Px(cx + size_px) + " " +
         Px(cy + size_px) + "M" + Px(cx - size_px) + " " + Px(cy + size_px) + "L" +
         Px(cx + size_px) + " " + Px(cy - size_px);
  }
  if (!d.empty())
    body_ += "<path fill=\"none\" stroke=\"" + color + "\" stroke-width=\"1.5\" d=\"" + d + "\"/>";
  AddLegend(legend, color, "cross");
}

void SvgPlot::Rect(double x0, double y0, double x1, double y1, const std::string& fill,
                   const std::string& stroke, const std::string& hover, double opacity) {
  const double a = Sx(std::min(x0, x1)), b = Sx(std::max(x0, x1));
  const double c = Sy(std::max(y0, y1)), d = Sy(std::min(y0, y1));
  body_ += "<rect x=\"" + Px(a) + "\" y=\"" + Px(c) + "\" width=\"" + Px(std::max(0.0, b - a)) +
           "\" height=\"" + Px(std::max(0.0, d - c)) + "\" fill=\"" + fill + "\" stroke=\"" + stroke +
           "\"" + (opacity < 1.0 ? " fill-opacity=\"" + FormatG(opacity, 3) + "\"" : "") + ">" +
           (hover.empty() ? "" : "<title>" + XmlEscape(hover) + "</title>") + "</rect>";
}

void SvgPlot::Polygon(const std::vector<double>& x, const std::vector<double>& y,
                      const std::string& fill, const std::string& stroke, const std::string& legend,
                      double opacity) {
  std::string points;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
    points += Px(Sx(x[i])) + "," + Px(Sy(y[i])) + " ";
  body_ += "<polygon fill=\"" + fill + "\" fill-opacity=\"" + FormatG(opacity, 3) + "\" stroke=\"" +
           stroke + "\" stroke-width=\"1\" points=\"" + points + "\"/>";
  AddLegend(legend, stroke == "none" ? fill : stroke, "band");
}

void SvgPlot::VLine(double x, const std::string& color, const std::string& legend,
                    const std::string& dash) {
  body_ += "<line x1=\"" + Px(Sx(x)) + "\" x2=\"" + Px(Sx(x)) + "\" y1=\"0\" y2=\"" +
           Px(height_ - top_ - bottom_) + "\" stroke=\"" + color + "\" stroke-width=\"1.5\"" +
           (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") + "/>";
  AddLegend(legend, color, dash.empty() ? "line" : "dash");
}

void SvgPlot::HLine(double y, const std::string& color, const std::string& dash) {
  body_ += "<line x1=\"0\" x2=\"" + Px(width_ - left_ - right_) + "\" y1=\"" + Px(Sy(y)) +
           "\" y2=\"" + Px(Sy(y)) + "\" stroke=\"" + color + "\" stroke-width=\"1\"" +
           (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") + "/>";
}

void SvgPlot::Label(double x, double y, const std::string& text, int size_px,
                    const std::string& color) {
  body_ += "<text x=\"" + Px(Sx(x)) + "\" y=\"" + Px(Sy(y)) + "\" font-size=\"" +
           std::to_string(size_px) + "\" fill=\"" + color + "\" text-anchor=\"middle\">" +
           XmlEscape(text) + "</text>";
}

std::string SvgPlot::Render() const {
  const double pw = width_ - left_ - right_;
  const double ph = height_ - top_ - bottom_;
  std::ostringstream os;
  os << "<svg class=\"plot\" width=\"" << width_ << "\" height=\"" << height_ << "\" viewBox=\"0 0 "
     << width_ << " " << height_ << "\" role=\"img\" aria-label=\"" << XmlEscape(title_) << "\">";
  os << "<title>" << XmlEscape(title_) << "</title>";
  os << "<rect x=\"0\" y=\"0\" width=\"" << width_ << "\" height=\"" << height_
     << "\" fill=\"#ffffff\"/>";
  os << "<text class=\"plot-title\" x=\"" << width_ / 2 << "\" y=\"16\" text-anchor=\"middle\" "
        "font-size=\"13\" font-weight=\"bold\">"
     << XmlEscape(title_) << "</text>";
  // Legend: one row under the title.
  double lx = left_;
  for (const auto& e : legend_) {
    const double y = 32;
    if (e.kind == "band")
      os << "<rect x=\"" << Px(lx) << "\" y=\"" << Px(y - 6) << "\" width=\"14\" height=\"9\" fill=\""
         << e.color << "\" fill-opacity=\"0.35\"/>";
    else if (e.kind == "point")
      os << "<circle cx=\"" << Px(lx + 7) << "\" cy=\"" << Px(y - 2) << "\" r=\"3\" fill=\"" << e.color
         << "\"/>";
    else if (e.kind == "cross")
      os << "<path d=\"M" << Px(lx + 3) << " " << Px(y - 6) << "L" << Px(lx + 11) << " " << Px(y + 2)
         << "M" << Px(lx + 3) << " " << Px(y + 2) << "L" << Px(lx + 11) << " " << Px(y - 6)
         << "\" stroke=\"" << e.color << "\" stroke-width=\"1.5\"/>";
    else
      os << "<line x1=\"" << Px(lx) << "\" x2=\"" << Px(lx + 14) << "\" y1=\"" << Px(y - 2)
         << "\" y2=\"" << Px(y - 2) << "\" stroke=\"" << e.color << "\" stroke-width=\"2\""
         << (e.kind == "dash" ? " stroke-dasharray=\"4 3\"" : "") << "/>";
    os << "<text x=\"" << Px(lx + 18) << "\" y=\"" << Px(y + 2) << "\" font-size=\"11\">"
       << XmlEscape(e.text) << "</text>";
    lx += 26 + 6.2 * static_cast<double>(e.text.size());
  }
  // Frame, grid and ticks.
  os << "<g transform=\"translate(" << left_ << "," << top_ << ")\">";
  os << "<rect x=\"0\" y=\"0\" width=\"" << Px(pw) << "\" height=\"" << Px(ph)
     << "\" fill=\"#fcfcfc\" stroke=\"#444\"/>";
  std::vector<double> xt = NiceTicks(x_.lo, x_.hi);
  if (whole_x_) {
    xt = NiceTicks(x_.lo, x_.hi, std::max(1, std::min(6, static_cast<int>(x_.hi - x_.lo))));
    xt.erase(std::remove_if(xt.begin(), xt.end(), [](double t) { return t != std::round(t); }), xt.end());
  }
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  for (double t : xt) {
    const double px = Sx(t);
    os << "<line x1=\"" << Px(px) << "\" x2=\"" << Px(px) << "\" y1=\"0\" y2=\"" << Px(ph)
       << "\" stroke=\"#e4e4e4\"/>";
    os << "<line x1=\"" << Px(px) << "\" x2=\"" << Px(px) << "\" y1=\"" << Px(ph) << "\" y2=\""
       << Px(ph + 5) << "\" stroke=\"#444\"/>";
    os << "<text class=\"tick\" x=\"" << Px(px) << "\" y=\"" << Px(ph + 17)
       << "\" font-size=\"10\" text-anchor=\"middle\">" << TickText(t, xstep) << "</text>";
  }
  const auto yt = NiceTicks(y_.lo, y_.hi);
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double t : yt) {
    const double py = Sy(t);
    os << "<line x1=\"0\" x2=\"" << Px(pw) << "\" y1=\"" << Px(py) << "\" y2=\"" << Px(py)
       << "\" stroke=\"#e4e4e4\"/>";
    os << "<line x1=\"-5\" x2=\"0\" y1=\"" << Px(py) << "\" y2=\"" << Px(py) << "\" stroke=\"#444\"/>";
    os << "<text class=\"tick\" x=\"-8\" y=\"" << Px(py + 3.5)
       << "\" font-size=\"10\" text-anchor=\"end\">" << TickText(t, ystep) << "</text>";
  }
  // Data, clipped to the frame by a nested viewport.
  os << "<svg x=\"0\" y=\"0\" width=\"" << Px(pw) << "\" height=\"" << Px(ph)
     << "\" overflow=\"hidden\">" << body_ << "</svg>";
  os << "</g>";
  os << "<text class=\"axis-label x-label\" x=\"" << Px(left_ + pw / 2) << "\" y=\""
     << Px(top_ + ph + 34) << "\" font-size=\"12\" text-anchor=\"middle\">" << XmlEscape(x_.label)
     << "</text>";
  os << "<text class=\"axis-label y-label\" transform=\"translate(16," << Px(top_ + ph / 2)
     << ") rotate(-90)\" font-size=\"12\" text-anchor=\"middle\">" << XmlEscape(y_.label)
     << "</text>";
  if (!note_.empty())
    os << "<text x=\"" << width_ - right_ << "\" y=\"" << height_ - 3
       << "\" font-size=\"9\" fill=\"#666\" text-anchor=\"end\">" << XmlEscape(note_) << "</text>";
  os << "</svg>";
  return os.str();
}

std::string RampColor(double fraction) {
  const double f = std::min(1.0, std::max(0.0, std::isfinite(fraction) ? fraction : 0.0));
  // White (255,255,255) to dark red (165,15,21), through a light red.
  const auto mix = [&](double a, double b) { return static_cast<int>(std::lround(a + (b - a) * f)); };
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", mix(255, 165), mix(255, 15), mix(255, 21));
  return buf;
}

// The style sheet of report.html and nightly.html.
const char* PageCss() {
  return R"CSS(
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 24px auto;
       max-width: 1000px; color: #222; background: #fff; }
h1 { font-size: 22px; } h2 { font-size: 18px; margin-top: 32px; border-bottom: 1px solid #ddd; }
table { border-collapse: collapse; margin: 8px 0; font-size: 13px; }
td, th { border: 1px solid #ccc; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
.fail { color: #b00020; font-weight: bold; } .pass { color: #1b7f3b; font-weight: bold; } .open { color: #8a5a00; font-weight: bold; }
figure { margin: 12px 0 20px 0; } figcaption { font-size: 12px; color: #555; max-width: 900px; }
code { background: #f5f5f5; padding: 1px 4px; font-size: 12px; }
.note { color: #666; font-size: 13px; }
)CSS";
}

}  // namespace gaitproof
