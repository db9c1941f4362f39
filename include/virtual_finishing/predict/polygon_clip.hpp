// Area of a triangle inside an axis-aligned rectangle (2D), for the cell areas of a surface grid.
#pragma once

#include <array>

#include <Eigen/Core>

namespace vf::predict {

using Vec2 = Eigen::Vector2d;

// Area (units of the coordinates squared) of the part of triangle `t` inside the rectangle
// [x0, x1] x [y0, y1]; the triangle is clipped against the four sides (Sutherland-Hodgman).
// Either vertex order is accepted.
double triangle_area_in_rectangle(const std::array<Vec2, 3>& t, double x0, double y0, double x1, double y1);

}  // namespace vf::predict
