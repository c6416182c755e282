#include "clients/plot/render_svg.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "clients/plot/svg_writer.h"
#include "clients/plot/view_transform.h"

namespace cdr::plot {
namespace {

constexpr const char* kOwnshipColour = "#1f4e9c";
constexpr const char* kConflictColour = "#d62728";
constexpr const char* kIntruderColours[] = {"#2ca02c", "#ff7f0e", "#9467bd",
                                            "#8c564b", "#17becf", "#e377c2"};
constexpr int kLeftPx = 70, kLegendPx = 250, kRightPx = 14, kBottomPx = 52;
constexpr int kTitlePx = 24, kNotePx = 17, kLegendRowPx = 22;

const char* IntruderColour(int b) {
  if (b < 0) return kOwnshipColour;
  return kIntruderColours[b % (sizeof kIntruderColours / sizeof kIntruderColours[0])];
}

// The drawn coordinates of a position: (east, north) or (east, up).
struct Uv {
  double u, v;
};
Uv Project(const Vector3d& p, Plane plane) {
  return plane == Plane::kVertical ? Uv{p.x(), p.z()} : Uv{p.x(), p.y()};
}

double ZoneHalfV(const EncounterPicture& pic) {
  return pic.plane == Plane::kVertical ? pic.zone.vertical_m : pic.zone.horizontal_m;
}

// The world box of everything drawn, padded.
Box DataBox(const EncounterPicture& pic) {
  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
  auto add = [&](double u, double v) {
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  };
  auto add_point = [&](const Vector3d& p) {
    const Uv q = Project(p, pic.plane);
    add(q.u, q.v);
  };
  for (const Track& t : pic.tracks)
    for (const Vector3d& p : t.points) add_point(p);
  for (const Cloud& c : pic.clouds)
    for (const Vector3d& p : c.points) add_point(p);
  for (const Vector3d& p : pic.zone_centres) {
    const Uv q = Project(p, pic.plane);
    add(q.u - pic.zone.horizontal_m, q.v - ZoneHalfV(pic));
    add(q.u + pic.zone.horizontal_m, q.v + ZoneHalfV(pic));
  }
  if (!(u0 <= u1)) u0 = -1000, u1 = 1000, v0 = -1000, v1 = 1000;
  const double pad_u = std::max(0.05 * (u1 - u0), 200.0);
  const double pad_v = std::max(0.05 * (v1 - v0), 100.0);
  return {u0 - pad_u, v0 - pad_v, u1 + pad_u, v1 + pad_v};
}

// A round tick spacing (1, 2 or 5 x 10^k) giving about `target` ticks.
double TickStep(double range, double target) {
  const double raw = range / std::max(1.0, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

int TickDecimals(double step_km) {
  return step_km >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step_km) - 1e-9));
}

std::string Points(const Track& t, const ViewTransform& view, Plane plane) {
  std::string s;
  for (const Vector3d& p : t.points) {
    const Uv q = Project(p, plane);
    if (!s.empty()) s += ' ';
    s += Num(view.PixelX(q.u), 1) + "," + Num(view.PixelY(q.v), 1);
  }
  return s;
}

const char* StyleClass(TrackStyle s) {
  switch (s) {
    case TrackStyle::kPlanned: return "track planned";
    case TrackStyle::kResolved: return "track resolved";
    case TrackStyle::kIntruderMean: return "track intruder-mean";
    case TrackStyle::kFlown: return "track flown";
  }
  return "track";
}

void DrawTrack(SvgWriter& w, const Track& t, const ViewTransform& view, Plane plane) {
  const std::string colour = IntruderColour(t.intruder);
  const std::string points = Points(t, view, plane);
  switch (t.style) {
    case TrackStyle::kPlanned:
      w.Empty("polyline", {{"class", StyleClass(t.style)}, {"points", points}, {"fill", "none"},
                           {"stroke", colour}, {"stroke-width", "2"},
                           {"stroke-dasharray", "9 6"}});
      break;
    case TrackStyle::kResolved:
      w.Empty("polyline", {{"class", StyleClass(t.style)}, {"points", points}, {"fill", "none"},
                           {"stroke", colour}, {"stroke-width", "4.5"},
                           {"stroke-linejoin", "round"}, {"stroke-linecap", "round"}});
      break;
    case TrackStyle::kIntruderMean:
      w.Empty("polyline", {{"class", StyleClass(t.style)}, {"points", points}, {"fill", "none"},
                           {"stroke", colour}, {"stroke-width", "1.5"},
                           {"stroke-opacity", "0.9"}});
      break;
    case TrackStyle::kFlown:
      w.Empty("polyline", {{"class", StyleClass(t.style)}, {"points", points}, {"fill", "none"},
                           {"stroke", colour}, {"stroke-width", "2.5"}});
      break;
  }
  // A marker at each step, larger at the start.
  w.Open("g", {{"class", "step-marks"}, {"fill", colour}});
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const Uv q = Project(t.points[k], plane);
    const double r = k == 0 ? 4.5 : (t.style == TrackStyle::kResolved ? 3.2 : 2.2);
    w.Empty("circle", {{"cx", Num(view.PixelX(q.u), 1)}, {"cy", Num(view.PixelY(q.v), 1)},
                       {"r", Num(r, 1)}});
  }
  w.Close();
}

void DrawStepLabels(SvgWriter& w, const Track& t, const ViewTransform& view, Plane plane) {
  w.Open("g", {{"class", "step-labels"}, {"font-size", "12"}, {"font-weight", "bold"},
               {"fill", IntruderColour(t.intruder)}, {"stroke", "white"},
               {"stroke-width", "3"}, {"paint-order", "stroke"}});
  for (std::size_t k = 1; k < t.points.size(); ++k) {
    // Offset to the left of the direction of travel.
    const Uv a = Project(t.points[k - 1], plane), b = Project(t.points[k], plane);
    double dx = view.PixelX(b.u) - view.PixelX(a.u), dy = view.PixelY(b.v) - view.PixelY(a.v);
    const double len = std::hypot(dx, dy);
    if (len > 1e-9) dx /= len, dy /= len; else dx = 1, dy = 0;
    const double x = view.PixelX(b.u) + 11 * dy, y = view.PixelY(b.v) - 11 * dx + 4;
    w.Text("text", {{"class", "step-label"}, {"x", Num(x, 1)}, {"y", Num(y, 1)},
                    {"text-anchor", "middle"}},
           std::to_string(k));
  }
  w.Close();
}

void DrawCloud(SvgWriter& w, const Cloud& c, const ViewTransform& view, Plane plane) {
  w.Open("g", {{"class", c.at_conflict ? "cloud conflict" : "cloud"},
               {"data-intruder", std::to_string(c.intruder)},
               {"data-step", std::to_string(c.step)},
               {"fill", c.at_conflict ? kConflictColour : IntruderColour(c.intruder)},
               {"fill-opacity", c.at_conflict ? "0.75" : "0.4"}});
  const std::string r = c.at_conflict ? "2" : "1.6";
  for (const Vector3d& p : c.points) {
    const Uv q = Project(p, plane);
    w.Empty("circle", {{"cx", Num(view.PixelX(q.u), 1)}, {"cy", Num(view.PixelY(q.v), 1)},
                       {"r", r}});
  }
  w.Close();
}

void DrawAxes(SvgWriter& w, const ViewTransform& view, const Box& px, Plane plane) {
  const Box vis = view.visible();
  w.Open("g", {{"class", "axis"}, {"font-size", "12"}, {"fill", "#333"}});
  w.Empty("rect", {{"class", "frame"}, {"x", Num(px.x0, 1)}, {"y", Num(px.y0, 1)},
                   {"width", Num(px.width(), 1)}, {"height", Num(px.height(), 1)},
                   {"fill", "none"}, {"stroke", "#444"}, {"stroke-width", "1"}});
  auto ticks = [&](bool horizontal_axis) {
    const double lo = (horizontal_axis ? vis.x0 : vis.y0) / 1000.0;
    const double hi = (horizontal_axis ? vis.x1 : vis.y1) / 1000.0;
    const double length_px = horizontal_axis ? px.width() : px.height();
    // Labels across need more room than labels stacked up.
    const double step = TickStep(hi - lo, length_px / (horizontal_axis ? 80.0 : 40.0));
    const int decimals = TickDecimals(step);
    for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
      const std::string label = Num(std::abs(t) < 1e-9 * step ? 0.0 : t, decimals);
      if (horizontal_axis) {
        const double x = view.PixelX(t * 1000.0);
        w.Empty("line", {{"class", "grid"}, {"x1", Num(x, 1)}, {"y1", Num(px.y0, 1)},
                         {"x2", Num(x, 1)}, {"y2", Num(px.y1, 1)}, {"stroke", "#e4e4e4"}});
        w.Empty("line", {{"class", "tick"}, {"x1", Num(x, 1)}, {"y1", Num(px.y1, 1)},
                         {"x2", Num(x, 1)}, {"y2", Num(px.y1 + 5, 1)}, {"stroke", "#444"}});
        w.Text("text", {{"x", Num(x, 1)}, {"y", Num(px.y1 + 19, 1)}, {"text-anchor", "middle"}},
               label);
      } else {
        const double y = view.PixelY(t * 1000.0);
        w.Empty("line", {{"class", "grid"}, {"x1", Num(px.x0, 1)}, {"y1", Num(y, 1)},
                         {"x2", Num(px.x1, 1)}, {"y2", Num(y, 1)}, {"stroke", "#e4e4e4"}});
        w.Empty("line", {{"class", "tick"}, {"x1", Num(px.x0 - 5, 1)}, {"y1", Num(y, 1)},
                         {"x2", Num(px.x0, 1)}, {"y2", Num(y, 1)}, {"stroke", "#444"}});
        w.Text("text", {{"x", Num(px.x0 - 8, 1)}, {"y", Num(y + 4, 1)}, {"text-anchor", "end"}},
               label);
      }
    }
  };
  ticks(true);
  ticks(false);
  w.Text("text", {{"class", "axis-title"}, {"x", Num(0.5 * (px.x0 + px.x1), 1)},
                  {"y", Num(px.y1 + 40, 1)}, {"text-anchor", "middle"}},
         "x, east (km)");
  const std::string ytitle = plane == Plane::kVertical ? "z, altitude (km)" : "y, north (km)";
  const double yc = 0.5 * (px.y0 + px.y1);
  w.Text("text", {{"class", "axis-title"}, {"x", "18"}, {"y", Num(yc, 1)},
                  {"text-anchor", "middle"}, {"transform", "rotate(-90 18 " + Num(yc, 1) + ")"}},
         ytitle);
  w.Close();
}

// One legend row: a swatch drawn by `swatch` at (x, y) and a label.
struct LegendRow {
  enum Kind { kDashed, kThick, kLine, kDots, kZone } kind;
  std::string colour;
  std::string label;
};

std::vector<LegendRow> LegendRows(const EncounterPicture& pic) {
  std::vector<LegendRow> rows;
  auto add_track = [&](const Track& t) {
    switch (t.style) {
      case TrackStyle::kPlanned:
        rows.push_back({LegendRow::kDashed, IntruderColour(t.intruder), t.name});
        break;
      case TrackStyle::kResolved:
        rows.push_back({LegendRow::kThick, IntruderColour(t.intruder), t.name});
        break;
      case TrackStyle::kFlown:
      case TrackStyle::kIntruderMean:
        rows.push_back({LegendRow::kLine, IntruderColour(t.intruder), t.name});
        break;
    }
  };
  // Ownship first, then per intruder its samples and tracks.
  for (const Track& t : pic.tracks)
    if (t.intruder < 0) add_track(t);
  const int intruders = static_cast<int>(pic.intruder_names.size());
  std::vector<bool> has_cloud(intruders, false);
  bool conflict = false;
  for (const Cloud& c : pic.clouds) {
    if (c.intruder >= 0 && c.intruder < intruders) has_cloud[c.intruder] = true;
    conflict |= c.at_conflict;
  }
  for (int b = 0; b < intruders; ++b) {
    if (has_cloud[b])
      rows.push_back({LegendRow::kDots, IntruderColour(b), pic.intruder_names[b] + " samples"});
    for (const Track& t : pic.tracks)
      if (t.intruder == b) add_track(t);
  }
  for (const Track& t : pic.tracks)
    if (t.intruder >= intruders) add_track(t);
  if (conflict) rows.push_back({LegendRow::kDots, kConflictColour, "samples at conflict step"});
  if (!pic.zone_centres.empty()) {
    const std::string size = pic.plane == Plane::kVertical
                                 ? Num(pic.zone.horizontal_m / 1000, 2) + "×" +
                                       Num(pic.zone.vertical_m / 1000, 2) + " km"
                                 : "r " + Num(pic.zone.horizontal_m / 1000, 2) + " km";
    std::string at;
    for (const std::string& label : pic.zone_labels) at += ", " + label;
    const std::string shape = pic.zone.shape == ZoneShape::kCylinder ? "cylinder " : "";
    rows.push_back({LegendRow::kZone, kConflictColour, "protected zone " + shape + size + at});
  }
  return rows;
}

void DrawLegend(SvgWriter& w, const std::vector<LegendRow>& rows, double x, double y) {
  w.Open("g", {{"class", "legend"}, {"font-size", "12"}, {"fill", "#222"}});
  w.Empty("rect", {{"x", Num(x, 1)}, {"y", Num(y, 1)}, {"width", Num(kLegendPx - 16, 1)},
                   {"height", Num(rows.size() * kLegendRowPx + 10, 1)}, {"fill", "white"},
                   {"stroke", "#bbb"}});
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const LegendRow& r = rows[i];
    const double cy = y + 16 + i * kLegendRowPx, x0 = x + 8, x1 = x + 36;
    switch (r.kind) {
      case LegendRow::kDashed:
      case LegendRow::kThick:
      case LegendRow::kLine:
        w.Empty("line", {{"x1", Num(x0, 1)}, {"y1", Num(cy, 1)}, {"x2", Num(x1, 1)},
                         {"y2", Num(cy, 1)}, {"stroke", r.colour},
                         {"stroke-width", r.kind == LegendRow::kThick ? "4.5" : "2"},
                         {"stroke-dasharray", r.kind == LegendRow::kDashed ? "7 4" : "none"}});
        break;
      case LegendRow::kDots:
        for (int k = 0; k < 4; ++k)
          w.Empty("circle", {{"cx", Num(x0 + 3 + 7 * k, 1)}, {"cy", Num(cy + (k % 2 ? 3 : -3), 1)},
                             {"r", "2.2"}, {"fill", r.colour}});
        break;
      case LegendRow::kZone:
        w.Empty("ellipse", {{"cx", Num(0.5 * (x0 + x1), 1)}, {"cy", Num(cy, 1)}, {"rx", "14"},
                            {"ry", "6"}, {"fill", r.colour}, {"fill-opacity", "0.06"},
                            {"stroke", r.colour}, {"stroke-dasharray", "4 3"}});
        break;
    }
    w.Text("text", {{"x", Num(x1 + 8, 1)}, {"y", Num(cy + 4, 1)}}, r.label);
  }
  w.Close();
}

}  // namespace

std::string RenderSvg(const EncounterPicture& pic, const RenderOptions& options) {
  const double stretch = pic.plane == Plane::kVertical && options.vertical_exaggeration > 0
                             ? options.vertical_exaggeration
                             : 1.0;
  std::vector<std::string> notes = pic.notes;
  if (stretch != 1.0) notes.push_back("vertical scale x" + Num(stretch, 2) + " (not to scale)");

  const double top = 12 + kTitlePx + kNotePx * notes.size() + 14;
  const double plot_w = std::max(100, options.width_px - kLeftPx - kLegendPx - kRightPx);
  const Box world = DataBox(pic);
  const double natural_h = plot_w * world.height() * stretch / world.width();
  const double plot_h = std::clamp(natural_h, static_cast<double>(options.min_plot_height_px),
                                   static_cast<double>(std::max(options.min_plot_height_px,
                                                                options.max_plot_height_px)));
  const Box px{kLeftPx, top, kLeftPx + plot_w, top + plot_h};
  const ViewTransform view = ViewTransform::Fit(world, px, stretch);
  const std::vector<LegendRow> legend = LegendRows(pic);
  const double height =
      std::max(px.y1 + kBottomPx, top + legend.size() * kLegendRowPx + 24.0);

  SvgWriter w(options.width_px, height);
  w.Empty("rect", {{"class", "background"}, {"width", "100%"}, {"height", "100%"},
                   {"fill", "white"}});
  w.Text("text", {{"class", "title"}, {"x", Num(kLeftPx, 0)}, {"y", "28"}, {"font-size", "17"},
                  {"font-weight", "bold"}, {"fill", "#111"}},
         pic.title);
  for (std::size_t i = 0; i < notes.size(); ++i)
    w.Text("text", {{"class", "note"}, {"x", Num(kLeftPx, 0)},
                    {"y", Num(28 + kNotePx * (i + 1), 0)}, {"font-size", "12"},
                    {"fill", "#444"}},
           notes[i]);

  w.Open("defs");
  w.Open("clipPath", {{"id", "plot-area"}});
  w.Empty("rect", {{"x", Num(px.x0, 1)}, {"y", Num(px.y0, 1)}, {"width", Num(px.width(), 1)},
                   {"height", Num(px.height(), 1)}});
  w.Close();
  w.Close();
  DrawAxes(w, view, px, pic.plane);

  w.Open("g", {{"class", "data"}, {"clip-path", "url(#plot-area)"}});
  for (const Vector3d& c : pic.zone_centres) {
    const Uv q = Project(c, pic.plane);
    const double rx = pic.zone.horizontal_m * view.scale_x(), ry = ZoneHalfV(pic) * view.scale_y();
    if (pic.zone.shape == ZoneShape::kCylinder && pic.plane == Plane::kVertical) {
      // The cylinder's section: a rectangle.
      w.Empty("rect", {{"class", "zone"}, {"x", Num(view.PixelX(q.u) - rx, 1)},
                       {"y", Num(view.PixelY(q.v) - ry, 1)}, {"width", Num(2 * rx, 1)},
                       {"height", Num(2 * ry, 1)},
                       {"fill", kConflictColour}, {"fill-opacity", "0.05"},
                       {"stroke", kConflictColour}, {"stroke-width", "1.5"},
                       {"stroke-dasharray", "6 4"}});
      continue;
    }
    w.Empty("ellipse", {{"class", "zone"}, {"cx", Num(view.PixelX(q.u), 1)},
                        {"cy", Num(view.PixelY(q.v), 1)}, {"rx", Num(rx, 1)}, {"ry", Num(ry, 1)},
                        {"fill", kConflictColour}, {"fill-opacity", "0.05"},
                        {"stroke", kConflictColour}, {"stroke-width", "1.5"},
                        {"stroke-dasharray", "6 4"}});
  }
  for (const Cloud& c : pic.clouds)
    if (!c.at_conflict) DrawCloud(w, c, view, pic.plane);
  for (const Cloud& c : pic.clouds)
    if (c.at_conflict) DrawCloud(w, c, view, pic.plane);
  for (const TrackStyle style : {TrackStyle::kIntruderMean, TrackStyle::kFlown,
                                 TrackStyle::kPlanned, TrackStyle::kResolved})
    for (const Track& t : pic.tracks)
      if (t.style == style && !t.points.empty()) DrawTrack(w, t, view, pic.plane);
  for (const Track& t : pic.tracks)
    if (t.step_labels) DrawStepLabels(w, t, view, pic.plane);
  // Intruder names at their start positions.
  w.Open("g", {{"class", "intruder-labels"}, {"font-size", "12"}, {"font-weight", "bold"},
               {"stroke", "white"}, {"stroke-width", "3"}, {"paint-order", "stroke"}});
  for (const Track& t : pic.tracks) {
    if (t.style != TrackStyle::kIntruderMean || t.points.empty() || t.intruder < 0 ||
        t.intruder >= static_cast<int>(pic.intruder_names.size()))
      continue;
    const Uv q = Project(t.points.front(), pic.plane);
    w.Text("text", {{"class", "intruder-label"}, {"x", Num(view.PixelX(q.u) + 8, 1)},
                    {"y", Num(view.PixelY(q.v) - 8, 1)}, {"fill", IntruderColour(t.intruder)}},
           pic.intruder_names[t.intruder]);
  }
  w.Close();
  w.Close();

  DrawLegend(w, legend, px.x1 + 16, top);
  return w.Finish();
}

}  // namespace cdr::plot
