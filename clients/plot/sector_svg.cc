#include "clients/plot/sector_svg.h"

#include <algorithm>
#include <cmath>

#include "clients/plot/svg_writer.h"
#include "clients/plot/view_transform.h"

namespace cdr::plot {
namespace {

constexpr const char* kConflictColour = "#d62728";
constexpr const char* kColours[] = {"#1f4e9c", "#2ca02c", "#ff7f0e", "#9467bd",
                                    "#8c564b", "#17becf", "#e377c2", "#7f7f00"};
constexpr const char* kGrey = "#9a9a9a";
constexpr int kMarginPx = 30, kTitlePx = 26, kNotePx = 17, kLegendPx = 64;

const char* ColourOf(const SectorTrack& t, size_t i) {
  return t.maneuverable ? kColours[i % (sizeof kColours / sizeof kColours[0])] : kGrey;
}

std::string Points(const std::vector<Vector3d>& p, const ViewTransform& v) {
  std::string s;
  for (const Vector3d& q : p) {
    if (!s.empty()) s += ' ';
    s += Num(v.PixelX(q.x()), 1) + "," + Num(v.PixelY(q.y()), 1);
  }
  return s;
}

// The position drawn for aircraft `t` at `step`: its track after when it has
// one and `after`, else before; the last point past the end.
const Vector3d* At(const SectorTrack& t, int step, bool after) {
  const auto& p = after && !t.after.empty() ? t.after : t.before;
  if (p.empty()) return nullptr;
  return &p[std::clamp<size_t>(static_cast<size_t>(std::max(step, 0)), 0, p.size() - 1)];
}

}  // namespace

std::string RenderSectorSvg(const SectorPicture& pic, int width_px) {
  width_px = std::max(width_px, 200);
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const SectorTrack& t : pic.aircraft)
    for (const auto* track : {&t.before, &t.after})
      for (const Vector3d& p : *track) {
        x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
        y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
      }
  if (!(x0 < x1)) x0 = -1000, x1 = 1000;
  if (!(y0 < y1)) y0 = -1000, y1 = 1000;
  const double pad = std::max({pic.zone_horizontal_m, 0.03 * (x1 - x0), 0.03 * (y1 - y0)});
  const Box world{x0 - pad, y0 - pad, x1 + pad, y1 + pad};
  const double plot_w = width_px - 2.0 * kMarginPx;
  const double plot_h = std::clamp(plot_w * world.height() / world.width(), 200.0, 1400.0);
  const double top = kMarginPx + kTitlePx + kNotePx * pic.notes.size();
  const Box px{double{kMarginPx}, top, kMarginPx + plot_w, top + plot_h};
  const ViewTransform view = ViewTransform::Fit(world, px);
  SvgWriter w(width_px, px.y1 + kLegendPx);
  w.Empty("rect", {{"width", "100%"}, {"height", "100%"}, {"fill", "white"}});
  w.Text("text", {{"class", "title"}, {"x", Num(kMarginPx)}, {"y", Num(kMarginPx + 8)},
                  {"font-size", "17"}, {"font-weight", "bold"}, {"font-family", "sans-serif"}},
         pic.title);
  for (size_t k = 0; k < pic.notes.size(); ++k)
    w.Text("text", {{"class", "note"}, {"x", Num(kMarginPx)},
                    {"y", Num(kMarginPx + kTitlePx + 4 + kNotePx * k)}, {"font-size", "13"},
                    {"font-family", "sans-serif"}, {"fill", "#333"}},
           pic.notes[k]);
  w.Empty("rect", {{"class", "frame"}, {"x", Num(px.x0)}, {"y", Num(px.y0)},
                   {"width", Num(px.width())}, {"height", Num(px.height())}, {"fill", "none"},
                   {"stroke", "#bbb"}});

  // Conflicts under the tracks: zone circles and a line between the two.
  for (const SectorConflict& c : pic.conflicts) {
    if (c.first < 0 || c.second < 0 || c.first >= static_cast<int>(pic.aircraft.size()) ||
        c.second >= static_cast<int>(pic.aircraft.size()))
      continue;
    const Vector3d* a = At(pic.aircraft[c.first], c.step, c.after);
    const Vector3d* b = At(pic.aircraft[c.second], c.step, c.after);
    if (a == nullptr || b == nullptr) continue;
    const std::string cls = c.after ? "conflict after" : "conflict before";
    w.Open("g", {{"class", cls}, {"stroke", kConflictColour}, {"fill", "none"}});
    for (const Vector3d* p : {a, b})
      w.Empty("circle", {{"class", "zone"}, {"cx", Num(view.PixelX(p->x()), 1)},
                         {"cy", Num(view.PixelY(p->y()), 1)},
                         {"r", Num(pic.zone_horizontal_m * view.scale_x(), 1)},
                         {"stroke-opacity", c.after ? "0.9" : "0.45"},
                         {"stroke-dasharray", c.after ? "none" : "4 3"}});
    w.Empty("line", {{"x1", Num(view.PixelX(a->x()), 1)}, {"y1", Num(view.PixelY(a->y()), 1)},
                     {"x2", Num(view.PixelX(b->x()), 1)}, {"y2", Num(view.PixelY(b->y()), 1)},
                     {"stroke-width", c.after ? "3" : "2"},
                     {"stroke-dasharray", c.after ? "none" : "6 4"}});
    w.Close();
  }
  for (size_t i = 0; i < pic.aircraft.size(); ++i) {
    const SectorTrack& t = pic.aircraft[i];
    const std::string colour = ColourOf(t, i);
    const bool moved = !t.after.empty();
    w.Empty("polyline", {{"class", "track before"}, {"points", Points(t.before, view)},
                         {"fill", "none"}, {"stroke", colour},
                         {"stroke-width", moved ? "1.2" : "1.6"},
                         {"stroke-dasharray", moved ? "5 4" : "none"},
                         {"stroke-opacity", moved ? "0.7" : "0.9"}});
    if (moved)
      w.Empty("polyline", {{"class", "track after"}, {"points", Points(t.after, view)},
                           {"fill", "none"}, {"stroke", colour}, {"stroke-width", "3.5"},
                           {"stroke-linejoin", "round"}, {"stroke-linecap", "round"}});
    if (!t.before.empty()) {
      const Vector3d& p = t.before.front();
      w.Empty("circle", {{"cx", Num(view.PixelX(p.x()), 1)}, {"cy", Num(view.PixelY(p.y()), 1)},
                         {"r", "3.5"}, {"fill", colour}});
      w.Text("text", {{"class", "aircraft-id"}, {"x", Num(view.PixelX(p.x()) + 5, 1)},
                      {"y", Num(view.PixelY(p.y()) - 5, 1)}, {"font-size", "11"},
                      {"font-family", "sans-serif"}, {"fill", colour}},
             t.id);
    }
  }
  // A scale bar of a round length near a fifth of the width.
  const double raw = world.width() / 5;
  const double p10 = std::pow(10.0, std::floor(std::log10(raw)));
  double length = p10;
  for (double m : {2.0, 5.0})
    if (m * p10 <= raw) length = m * p10;
  const double sy = px.y1 + 24, sx = px.x0;
  w.Open("g", {{"class", "scale"}, {"stroke", "#222"}, {"font-size", "12"},
               {"font-family", "sans-serif"}});
  w.Empty("line", {{"x1", Num(sx)}, {"y1", Num(sy)}, {"x2", Num(sx + length * view.scale_x(), 1)},
                   {"y2", Num(sy)}, {"stroke-width", "2"}});
  w.Text("text", {{"x", Num(sx + length * view.scale_x() + 8, 1)}, {"y", Num(sy + 4)},
                  {"stroke", "none"}, {"fill", "#222"}},
         Num(length / 1000, 1) + " km");
  w.Close();
  w.Open("g", {{"class", "legend"}, {"font-size", "12"}, {"font-family", "sans-serif"},
               {"fill", "#222"}});
  w.Text("text", {{"x", Num(px.x0 + 200)}, {"y", Num(sy + 4)}},
         "thin: plan before (dashed: replaced by a maneuver); thick: plan after; grey: not "
         "maneuverable");
  w.Text("text", {{"x", Num(px.x0 + 200)}, {"y", Num(sy + 20)}},
         "red: pair in conflict at its earliest step (dashed: before only; solid: still after), "
         "zones r " + Num(pic.zone_horizontal_m / 1000, 2) + " km");
  w.Close();
  return w.Finish();
}

}  // namespace cdr::plot
