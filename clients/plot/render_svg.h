// Draws an EncounterPicture as a standalone SVG document: axes with km ticks,
// a legend, equal aspect ratio (one metre is as long across as up, unless a
// vertical exaggeration is asked for and stated on the picture).
#ifndef CDR_CLIENTS_PLOT_RENDER_SVG_H_
#define CDR_CLIENTS_PLOT_RENDER_SVG_H_

#include <string>

#include "clients/plot/picture.h"

namespace cdr::plot {

struct RenderOptions {
  int width_px = 900;              // total width; the height follows the data's aspect
  int max_plot_height_px = 900;    // a tall extent is shrunk to fit (aspect kept)
  int min_plot_height_px = 240;    // a flat extent is padded to this (aspect kept)
  // Vertical plane only: the z axis is drawn this many times longer than the
  // x axis per metre (1 = to scale). The picture says so when != 1.
  double vertical_exaggeration = 1.0;
};

// The SVG text (UTF-8, well-formed XML). Element classes name what they
// draw, for tests and styling: "track planned|resolved|intruder-mean|flown",
// "step-label", "cloud" (a <g> per Cloud, with data-intruder and data-step,
// one <circle> per point), "cloud conflict" for at_conflict clouds, "zone",
// "axis", "tick", "legend", "note".
std::string RenderSvg(const EncounterPicture& picture, const RenderOptions& options = {});

}  // namespace cdr::plot

#endif  // CDR_CLIENTS_PLOT_RENDER_SVG_H_
