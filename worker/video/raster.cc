// Triangles by edge functions over their bounding box, lines by stepping along their longer
// axis; depth as 1 / distance, which is linear in screen space.
#include "worker/video/raster.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace ribo {
namespace {

std::uint8_t ToByte(float v) {
  // Never negative here, so adding a half and truncating rounds.
  // NOLINTNEXTLINE(bugprone-incorrect-roundings)
  return static_cast<std::uint8_t>(std::clamp(v, 0.0F, 1.0F) * 255.0F + 0.5F);
}

Rgb Mix(Rgb p, Rgb q, double t) {
  const auto f = static_cast<float>(t);
  return {p.r + f * (q.r - p.r), p.g + f * (q.g - p.g), p.b + f * (q.b - p.b)};
}

struct Vertex {
  Eigen::Vector3d at;
  Rgb colour;
};

// A triangle's part with z <= -near (Sutherland-Hodgman against one plane): at most four
// corners, kept on the stack since every triangle of every frame passes here.
struct Clipped {
  std::array<Vertex, 4> corners;
  std::size_t size = 0;
};

Clipped ClipNear(const std::array<Vertex, 3>& triangle, double near) {
  Clipped out;
  for (std::size_t i = 0; i < 3; ++i) {
    const Vertex& p = triangle[i];
    const Vertex& q = triangle[(i + 1) % 3];
    const bool p_in = p.at.z() <= -near;
    const bool q_in = q.at.z() <= -near;
    if (p_in) out.corners[out.size++] = p;
    if (p_in != q_in) {
      const double t = (-near - p.at.z()) / (q.at.z() - p.at.z());
      out.corners[out.size++] = {p.at + t * (q.at - p.at), Mix(p.colour, q.colour, t)};
    }
  }
  return out;
}

}  // namespace

Raster::Raster(int width, int height, double vertical_fov_deg, double near_m, Rgb background)
    : width_(width),
      height_(height),
      focal_px_(0.5 * height / std::tan(0.5 * vertical_fov_deg * std::numbers::pi / 180.0)),
      near_m_(near_m),
      colour_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), background),
      inverse_depth_(colour_.size(), 0.0) {}

Raster::Projected Raster::Project(const Eigen::Vector3d& view) const {
  const double depth = -view.z();
  return {0.5 * width_ + focal_px_ * view.x() / depth, 0.5 * height_ - focal_px_ * view.y() / depth,
          1.0 / depth};
}

void Raster::Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      Rgb colour) {
  Triangle(a, b, c, colour, colour, colour);
}

void Raster::Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      Rgb colour_a, Rgb colour_b, Rgb colour_c) {
  const Clipped clipped = ClipNear({{{a, colour_a}, {b, colour_b}, {c, colour_c}}}, near_m_);
  if (clipped.size < 3) return;
  const auto& v = clipped.corners;
  const Corner first{Project(v[0].at), v[0].colour};
  for (std::size_t i = 1; i + 1 < clipped.size; ++i) {
    FillProjected(first, {Project(v[i].at), v[i].colour}, {Project(v[i + 1].at), v[i + 1].colour});
  }
}

void Raster::FillProjected(const Corner& ca, const Corner& cb, const Corner& cc) {
  const Projected& a = ca.at;
  const Projected& b = cb.at;
  const Projected& c = cc.at;
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (std::abs(area) < 1e-12) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
  for (int y = y0; y <= y1; ++y) {
    const double py = y + 0.5;
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5;
      // Barycentric weights of the pixel's centre; all of one sign inside.
      const double wa = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
      const double wb = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
      const double wc = 1.0 - wa - wb;
      if (wa < 0 || wb < 0 || wc < 0) continue;
      const double inverse_depth =
          wa * a.inverse_depth + wb * b.inverse_depth + wc * c.inverse_depth;
      const std::size_t i = Index(x, y);
      if (inverse_depth <= inverse_depth_[i]) continue;
      inverse_depth_[i] = inverse_depth;
      const auto fa = static_cast<float>(wa);
      const auto fb = static_cast<float>(wb);
      const auto fc = static_cast<float>(wc);
      colour_[i] = {fa * ca.colour.r + fb * cb.colour.r + fc * cc.colour.r,
                    fa * ca.colour.g + fb * cb.colour.g + fc * cc.colour.g,
                    fa * ca.colour.b + fb * cb.colour.b + fc * cc.colour.b};
    }
  }
}

void Raster::Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Rgb colour, int width_px,
                  double on_surface) {
  Eigen::Vector3d p = a;
  Eigen::Vector3d q = b;
  const bool p_in = p.z() <= -near_m_;
  const bool q_in = q.z() <= -near_m_;
  if (!p_in && !q_in) return;
  if (p_in != q_in) {
    const Eigen::Vector3d cut = p + (-near_m_ - p.z()) / (q.z() - p.z()) * (q - p);
    (p_in ? q : p) = cut;
  }
  const Projected s = Project(p);
  const Projected e = Project(q);
  // The part of the line inside the frame (with its width as a margin): a grid line 50 m long
  // seen from a few metres away spans far more pixels than the frame holds.
  double t0 = 0.0;
  double t1 = 1.0;
  const auto clip = [&t0, &t1](double from, double to, double low, double high) {
    const double d = to - from;
    if (std::abs(d) < 1e-12) return from >= low && from <= high;
    double ta = (low - from) / d;
    double tb = (high - from) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    return t0 <= t1;
  };
  const double margin = width_px + 1.0;
  if (!clip(s.x, e.x, -margin, width_ + margin) || !clip(s.y, e.y, -margin, height_ + margin))
    return;
  // Steps of at most one pixel along the longer axis.
  const double span = (t1 - t0) * std::max(std::abs(e.x - s.x), std::abs(e.y - s.y));
  const int steps = static_cast<int>(std::ceil(span));
  const int half = width_px / 2;
  for (int k = 0; k <= steps; ++k) {
    const double t = t0 + (t1 - t0) * k / std::max(steps, 1);
    const double x = s.x + t * (e.x - s.x);
    const double y = s.y + t * (e.y - s.y);
    const double inverse_depth = s.inverse_depth + t * (e.inverse_depth - s.inverse_depth);
    const int cx = static_cast<int>(std::floor(x));
    const int cy = static_cast<int>(std::floor(y));
    if (!Visible(cx, cy, inverse_depth, on_surface)) continue;
    for (int dy = -half; dy < width_px - half; ++dy) {
      for (int dx = -half; dx < width_px - half; ++dx) Paint(cx + dx, cy + dy, colour);
    }
  }
}

// The line's own pixel decides for its whole width: seen at a grazing angle, the pixel beside a
// line on the ground shows ground farther away, which the line's depth would wrongly pass.
bool Raster::Visible(int x, int y, double inverse_depth, double on_surface) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return false;
  return inverse_depth >= inverse_depth_[Index(x, y)] * (1.0 - on_surface);
}

void Raster::Paint(int x, int y, Rgb colour) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  colour_[Index(x, y)] = colour;
}

Image Raster::Downsampled(int factor) const {
  Image image{width_ / factor, height_ / factor, {}};
  image.rgb.resize(3 * static_cast<std::size_t>(image.width) *
                   static_cast<std::size_t>(image.height));
  const auto samples = static_cast<float>(factor * factor);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      Rgb sum;
      for (int dy = 0; dy < factor; ++dy) {
        for (int dx = 0; dx < factor; ++dx) {
          const Rgb& c = colour_[Index(x * factor + dx, y * factor + dy)];
          sum.r += c.r;
          sum.g += c.g;
          sum.b += c.b;
        }
      }
      std::uint8_t* out =
          &image.rgb[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                          static_cast<std::size_t>(x))];
      out[0] = ToByte(sum.r / samples);
      out[1] = ToByte(sum.g / samples);
      out[2] = ToByte(sum.b / samples);
    }
  }
  return image;
}

}  // namespace ribo
