#include "clients/plot/view_transform.h"

#include <algorithm>

namespace cdr::plot {

ViewTransform ViewTransform::Fit(const Box& world, const Box& pixels, double y_stretch) {
  ViewTransform t;
  t.sx_ = std::min(pixels.width() / world.width(), pixels.height() / (world.height() * y_stretch));
  t.sy_ = t.sx_ * y_stretch;
  const double visible_w = pixels.width() / t.sx_;
  const double visible_h = pixels.height() / t.sy_;
  const double cx = 0.5 * (world.x0 + world.x1), cy = 0.5 * (world.y0 + world.y1);
  t.visible_ = {cx - 0.5 * visible_w, cy - 0.5 * visible_h, cx + 0.5 * visible_w,
                cy + 0.5 * visible_h};
  t.wx0_ = t.visible_.x0;
  t.wy0_ = t.visible_.y0;
  t.px0_ = pixels.x0;
  t.py1_ = pixels.y1;
  return t;
}

}  // namespace cdr::plot
