// Triangle-rectangle clipping (polygon_clip.hpp).
#include "virtual_finishing/predict/polygon_clip.hpp"

#include <cmath>
#include <vector>

namespace vf::predict {

namespace {

// Keeps the part of polygon `in` where side(p) >= 0; side is linear along an edge.
template <class Side>
std::vector<Vec2> clip(const std::vector<Vec2>& in, Side side) {
  std::vector<Vec2> out;
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = in[i];
    const Vec2& b = in[(i + 1) % n];
    const double sa = side(a), sb = side(b);
    if (sa >= 0.0) out.push_back(a);
    if ((sa >= 0.0) != (sb >= 0.0)) out.push_back(a + (b - a) * (sa / (sa - sb)));
  }
  return out;
}

}  // namespace

double triangle_area_in_rectangle(const std::array<Vec2, 3>& t, double x0, double y0, double x1, double y1) {
  std::vector<Vec2> p(t.begin(), t.end());
  p = clip(p, [x0](const Vec2& q) { return q.x() - x0; });
  p = clip(p, [x1](const Vec2& q) { return x1 - q.x(); });
  p = clip(p, [y0](const Vec2& q) { return q.y() - y0; });
  p = clip(p, [y1](const Vec2& q) { return y1 - q.y(); });
  double twice = 0.0;  // shoelace formula
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % p.size()];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * std::abs(twice);
}

}  // namespace vf::predict
