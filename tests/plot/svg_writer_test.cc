// The SVG writer (escaping, well-formedness), the world -> pixel transform
// (aspect ratio) and RenderSvg's geometry on a hand-made picture.
#include "clients/plot/svg_writer.h"

#include <cmath>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "clients/plot/render_svg.h"
#include "clients/plot/view_transform.h"
#include "tests/plot/svg_xml.h"
#include "tests/testing/status_matchers.h"

namespace cdr::plot {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::ParseXml;

TEST(XmlEscape, ReplacesTheFiveSpecialCharacters) {
  EXPECT_EQ(XmlEscape(R"(a<b>&"c"'d')"), "a&lt;b&gt;&amp;&quot;c&quot;&apos;d&apos;");
  EXPECT_EQ(XmlEscape("plain text 1.5 km"), "plain text 1.5 km");
}

TEST(XmlEscape, DropsControlCharactersXmlForbids) {
  EXPECT_EQ(XmlEscape(std::string("a\x01" "b\x1f\tc\nd", 8)), "ab\tc\nd");
}

TEST(Num, PrintsCompactly) {
  EXPECT_EQ(Num(12.5), "12.5");
  EXPECT_EQ(Num(3.0), "3");
  EXPECT_EQ(Num(-0.001), "0");
  EXPECT_EQ(Num(-0.25), "-0.25");
  EXPECT_EQ(Num(1.23456, 3), "1.235");
  EXPECT_EQ(Num(NAN), "0");
}

TEST(SvgWriter, NastyStringsRoundTripThroughAnXmlParser) {
  const std::string nasty = "B<1> & \"x\" 'y' ]]> </svg> &amp;";
  SvgWriter w(100, 50);
  w.Open("g", {{"class", "outer"}, {"data-name", nasty}});
  w.Text("text", {{"x", "1"}}, nasty);
  w.Empty("circle", {{"cx", "1"}, {"cy", "2"}, {"r", "3"}});
  const std::string svg = w.Finish();  // closes <g> and <svg>
  const auto doc = ParseXml(svg);
  ASSERT_THAT(doc, IsOk()) << svg;
  EXPECT_EQ((*doc)->tag, "svg");
  EXPECT_EQ((*doc)->Attr("viewBox"), "0 0 100 50");
  const auto groups = (*doc)->FindAll("g", "outer");
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0]->Attr("data-name"), nasty);
  ASSERT_EQ((*doc)->Count("text"), 1);
  EXPECT_EQ((*doc)->FindAll("text")[0]->text, nasty);
  EXPECT_EQ((*doc)->Count("circle"), 1);
}

TEST(SvgXmlParser, RejectsMalformedDocuments) {
  EXPECT_FALSE(ParseXml("<svg><g></svg>").ok());
  EXPECT_FALSE(ParseXml("<svg a=\"1\" a=\"2\"/>").ok());
  EXPECT_FALSE(ParseXml("<svg>a & b</svg>").ok());
  EXPECT_FALSE(ParseXml("<svg>").ok());
  EXPECT_TRUE(ParseXml("<?xml version=\"1.0\"?>\n<svg><g/></svg>\n").ok());
}

TEST(ViewTransform, KeepsTheAspectRatioAndFitsTheWorldBox) {
  const Box world{-2000, 100, 18000, 5100};  // 20 km x 5 km
  const Box pixels{70, 40, 670, 640};        // 600 x 600 px
  const ViewTransform t = ViewTransform::Fit(world, pixels);
  EXPECT_DOUBLE_EQ(t.scale_x(), t.scale_y());
  EXPECT_DOUBLE_EQ(t.scale_x(), 600.0 / 20000.0);  // the wide side decides
  // Every corner of the world box lands in the pixel box; y points up.
  for (const double x : {world.x0, world.x1})
    for (const double y : {world.y0, world.y1}) {
      EXPECT_GE(t.PixelX(x), pixels.x0 - 1e-9);
      EXPECT_LE(t.PixelX(x), pixels.x1 + 1e-9);
      EXPECT_GE(t.PixelY(y), pixels.y0 - 1e-9);
      EXPECT_LE(t.PixelY(y), pixels.y1 + 1e-9);
    }
  EXPECT_LT(t.PixelY(world.y1), t.PixelY(world.y0));
  EXPECT_NEAR(t.PixelX(world.x0), pixels.x0, 1e-9);
  EXPECT_NEAR(t.PixelX(world.x1), pixels.x1, 1e-9);
  // The visible box is the world box widened on its short side, same centre.
  const Box v = t.visible();
  EXPECT_NEAR(v.width(), 20000, 1e-6);
  EXPECT_NEAR(v.height(), 20000, 1e-6);
  EXPECT_NEAR(0.5 * (v.y0 + v.y1), 2600, 1e-9);
  // A circle stays a circle: equal world lengths, equal pixel lengths.
  EXPECT_NEAR(t.PixelX(1000) - t.PixelX(0), t.PixelY(0) - t.PixelY(1000), 1e-9);
}

TEST(ViewTransform, TallWorldIsLimitedByHeightAndStretchIsExact) {
  const Box world{0, 0, 1000, 4000};
  const Box pixels{0, 0, 400, 400};
  const ViewTransform t = ViewTransform::Fit(world, pixels);
  EXPECT_DOUBLE_EQ(t.scale_y(), 0.1);
  EXPECT_DOUBLE_EQ(t.scale_x(), 0.1);
  const ViewTransform s = ViewTransform::Fit(world, pixels, 2.5);
  EXPECT_DOUBLE_EQ(s.scale_y(), 2.5 * s.scale_x());
  EXPECT_NEAR(s.PixelY(world.y0) - s.PixelY(world.y1), 400, 1e-9);
}

// A picture with known geometry.
EncounterPicture HandMadePicture(Plane plane) {
  EncounterPicture pic;
  pic.title = "hand <made> & \"checked\"";
  pic.plane = plane;
  pic.zone = {5000, 1000};
  pic.intruder_names = {"B1"};
  Track planned{"current plan", {}, TrackStyle::kPlanned, -1, false};
  Track resolved{"maneuver", {}, TrackStyle::kResolved, -1, true};
  for (int k = 0; k <= 4; ++k) {
    planned.points.push_back(Vector3d(1000.0 * k, 0, 3000));
    resolved.points.push_back(Vector3d(1000.0 * k, 100.0 * k, 3000 + 100.0 * k));
  }
  pic.tracks = {planned, resolved};
  for (int n = 1; n <= 4; ++n) {
    Cloud c{0, n, {}, n == 3};
    for (int r = 0; r < 7; ++r) c.points.push_back(Vector3d(9000 - 500.0 * n + 30 * r, 50.0 * r, 2900));
    pic.clouds.push_back(c);
  }
  pic.zone_centres = {Vector3d(3000, 0, 3000)};
  pic.zone_labels = {"step 3"};
  pic.notes = {"a note"};
  return pic;
}

// Pixels per km along x and along y, from the labelled axis ticks.
std::pair<double, double> PixelsPerKm(const ::cdr::testing::XmlElement& svg) {
  std::vector<double> xs, ys;
  for (const auto* tick : svg.FindAll("line", "tick")) {
    if (tick->Attr("x1") == tick->Attr("x2")) xs.push_back(tick->Number("x1"));
    else ys.push_back(tick->Number("y1"));
  }
  std::vector<double> xlabels, ylabels;  // tick labels are the <text> after each tick
  const auto axis = svg.FindAll("g", "axis");
  EXPECT_EQ(axis.size(), 1u);
  for (const auto& child : axis[0]->children)
    if (child->tag == "text" && child->Attr("class").empty()) {
      (child->Attr("text-anchor") == "middle" ? xlabels : ylabels).push_back(std::stod(child->text));
    }
  EXPECT_GE(xs.size(), 2u);
  EXPECT_GE(ys.size(), 2u);
  EXPECT_EQ(xs.size(), xlabels.size());
  EXPECT_EQ(ys.size(), ylabels.size());
  if (xs.size() < 2 || ys.size() < 2 || xs.size() != xlabels.size() || ys.size() != ylabels.size())
    return {0, 0};
  return {(xs.back() - xs.front()) / (xlabels.back() - xlabels.front()),
          (ys.front() - ys.back()) / (ylabels.back() - ylabels.front())};
}

TEST(RenderSvg, HorizontalPictureHasEqualAspectAndACircularZone) {
  const std::string svg = RenderSvg(HandMadePicture(Plane::kHorizontal));
  const auto doc = ParseXml(svg);
  ASSERT_THAT(doc, IsOk());
  const auto [px_per_km_x, px_per_km_y] = PixelsPerKm(**doc);
  EXPECT_GT(px_per_km_x, 0);
  // Pixel coordinates are written to 0.1 px.
  EXPECT_NEAR(px_per_km_x, px_per_km_y, 2e-3 * px_per_km_x);
  const auto zones = (*doc)->FindAll("ellipse", "zone");
  ASSERT_EQ(zones.size(), 1u);
  EXPECT_NEAR(zones[0]->Number("rx"), 5 * px_per_km_x, 0.1);
  EXPECT_NEAR(zones[0]->Number("ry"), 5 * px_per_km_y, 0.1);
  EXPECT_EQ((*doc)->FindAll("text", "title")[0]->text, "hand <made> & \"checked\"");
}

TEST(RenderSvg, VerticalPictureDrawsTheZoneAsAnEllipseToScale) {
  for (const double exaggeration : {1.0, 3.0}) {
    RenderOptions options;
    options.vertical_exaggeration = exaggeration;
    const auto doc = ParseXml(RenderSvg(HandMadePicture(Plane::kVertical), options));
    ASSERT_THAT(doc, IsOk());
    const auto [px_per_km_x, px_per_km_z] = PixelsPerKm(**doc);
    EXPECT_NEAR(px_per_km_z, exaggeration * px_per_km_x, 2e-3 * px_per_km_z);
    const auto zones = (*doc)->FindAll("ellipse", "zone");
    ASSERT_EQ(zones.size(), 1u);
    EXPECT_NEAR(zones[0]->Number("rx"), 5 * px_per_km_x, 0.1);
    EXPECT_NEAR(zones[0]->Number("ry"), 1 * px_per_km_z, 0.1);
    bool says_scale = false;
    for (const auto* note : (*doc)->FindAll("text", "note"))
      says_scale |= note->text.find("vertical scale") != std::string::npos;
    EXPECT_EQ(says_scale, exaggeration != 1.0);
  }
}

TEST(RenderSvg, ACylinderZoneIsARectangleInTheVerticalPlaneAndACircleFromAbove) {
  EncounterPicture vertical = HandMadePicture(Plane::kVertical);
  vertical.zone.shape = ZoneShape::kCylinder;
  const auto doc = ParseXml(RenderSvg(vertical));
  ASSERT_THAT(doc, IsOk());
  const auto [px_per_km_x, px_per_km_z] = PixelsPerKm(**doc);
  EXPECT_EQ((*doc)->Count("ellipse", "zone"), 0);
  const auto rects = (*doc)->FindAll("rect", "zone");
  ASSERT_EQ(rects.size(), 1u);
  EXPECT_NEAR(rects[0]->Number("width"), 10 * px_per_km_x, 0.2);
  EXPECT_NEAR(rects[0]->Number("height"), 2 * px_per_km_z, 0.2);
  bool legend = false;
  for (const auto* text : (*doc)->FindAll("text"))
    legend |= text->text.find("protected zone cylinder") != std::string::npos;
  EXPECT_TRUE(legend);
  EncounterPicture horizontal = HandMadePicture(Plane::kHorizontal);
  horizontal.zone.shape = ZoneShape::kCylinder;
  const auto top = ParseXml(RenderSvg(horizontal));
  ASSERT_THAT(top, IsOk());
  EXPECT_EQ((*top)->Count("ellipse", "zone"), 1);
  EXPECT_EQ((*top)->Count("rect", "zone"), 0);
}

TEST(RenderSvg, DrawsEveryCloudPointTrackAndStepLabel) {
  const EncounterPicture pic = HandMadePicture(Plane::kHorizontal);
  const auto doc = ParseXml(RenderSvg(pic));
  ASSERT_THAT(doc, IsOk());
  EXPECT_EQ((*doc)->Count("polyline", "planned"), 1);
  EXPECT_EQ((*doc)->Count("polyline", "resolved"), 1);
  const auto labels = (*doc)->FindAll("text", "step-label");
  ASSERT_EQ(labels.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(labels[k]->text, std::to_string(k + 1));
  const auto clouds = (*doc)->FindAll("g", "cloud");
  ASSERT_EQ(clouds.size(), pic.clouds.size());
  std::set<int> conflict_steps;
  for (const auto* c : clouds) {
    EXPECT_EQ(c->Count("circle"), 7);
    if (c->HasClass("conflict")) conflict_steps.insert(std::stoi(c->Attr("data-step")));
  }
  EXPECT_EQ(conflict_steps, std::set<int>{3});
  // The resolved polyline has one vertex per point.
  const std::string points = (*doc)->FindAll("polyline", "resolved")[0]->Attr("points");
  EXPECT_EQ(std::count(points.begin(), points.end(), ','), 5);
  // The legend names the zone's step.
  bool zone_legend = false;
  for (const auto* t : (*doc)->FindAll("g", "legend")[0]->FindAll("text"))
    zone_legend |= t->text.find("protected zone") != std::string::npos &&
                   t->text.find("step 3") != std::string::npos;
  EXPECT_TRUE(zone_legend);
}

}  // namespace
}  // namespace cdr::plot
