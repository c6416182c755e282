// The world -> pixel map of a plot: a world box (metres, or any linear unit)
// fitted into a pixel box with one scale for both axes (the y axis optionally
// stretched by a stated factor), centred, y pointing up. What a picture
// promises as "equal aspect ratio" is this transform.
#ifndef CDR_CLIENTS_PLOT_VIEW_TRANSFORM_H_
#define CDR_CLIENTS_PLOT_VIEW_TRANSFORM_H_

namespace cdr::plot {

struct Box {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;  // x0 < x1, y0 < y1
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
};

class ViewTransform {
 public:
  // Fits `world` into `pixels` (pixel y grows downwards; pixels.y0 is the
  // top): scale = min(pixel width / world width, pixel height / (world height
  // * y_stretch)); the world box is centred and its shorter side widened so
  // that visible() fills the pixel box. REQUIRES: both boxes non-empty,
  // y_stretch > 0.
  static ViewTransform Fit(const Box& world, const Box& pixels, double y_stretch = 1.0);

  double PixelX(double x) const { return px0_ + (x - wx0_) * sx_; }
  double PixelY(double y) const { return py1_ - (y - wy0_) * sy_; }
  double scale_x() const { return sx_; }  // pixels per world unit
  double scale_y() const { return sy_; }  // = scale_x * y_stretch
  // The world box the pixel box shows (contains the fitted box).
  Box visible() const { return visible_; }

 private:
  double wx0_ = 0, wy0_ = 0, px0_ = 0, py1_ = 0, sx_ = 1, sy_ = 1;
  Box visible_;
};

}  // namespace cdr::plot

#endif  // CDR_CLIENTS_PLOT_VIEW_TRANSFORM_H_
