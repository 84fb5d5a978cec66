// Raster: the pixels of one video frame. A colour buffer with a depth buffer and the two
// primitives a replay's scene is made of, flat-coloured triangles and lines, given in the
// camera's frame (x right, y up, looking along -z). Both are clipped at the near plane,
// projected through a pinhole and depth-tested. Pure: pixels in memory, no files.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace ribo {

// A display colour (sRGB), each channel in [0, 1].
struct Rgb {
  float r = 0;
  float g = 0;
  float b = 0;
};

// 8-bit RGB, row-major from the top row.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // 3 * width * height.
};

class Raster {
 public:
  // REQUIRES: width, height > 0; 0 < vertical_fov_deg < 180; near_m > 0.
  Raster(int width, int height, double vertical_fov_deg, double near_m, Rgb background);

  // The parts of the triangle nearer than every surface drawn so far cover their pixels.
  void Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                Rgb colour);
  // The same with a colour at each corner, blended across the triangle (smooth shading).
  void Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                Rgb colour_a, Rgb colour_b, Rgb colour_c);
  // A line `width_px` wide, hidden behind nearer surfaces; lines do not hide each other. A line
  // that lies on a surface (a box's edge on its faces) passes `on_surface`: then this share of
  // its depth in front of a surface still counts as on it, despite rounding.
  void Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Rgb colour, int width_px,
            double on_surface = 0);

  // Each `factor` x `factor` block of pixels averaged into one (supersampling's last step).
  // REQUIRES: width and height divisible by factor.
  Image Downsampled(int factor) const;

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Projected {
    double x = 0;
    double y = 0;
    double inverse_depth = 0;  // 1 / distance along the view axis: linear on the screen.
  };
  Projected Project(const Eigen::Vector3d& view) const;
  struct Corner {
    Projected at;
    Rgb colour;
  };
  void FillProjected(const Corner& a, const Corner& b, const Corner& c);
  // The buffers' index of pixel (x, y). REQUIRES: it is inside the frame.
  std::size_t Index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  }
  bool Visible(int x, int y, double inverse_depth, double on_surface) const;
  void Paint(int x, int y, Rgb colour);

  int width_;
  int height_;
  double focal_px_;
  double near_m_;
  std::vector<Rgb> colour_;
  std::vector<double> inverse_depth_;  // 0 where nothing is drawn: infinitely far.
};

}  // namespace ribo
