// A grid of square cells over one planar region of a triangle mesh (the measured face of a
// workpiece), in the mesh's body frame. SPEC 9: the cells are the patches A_c of I_c.
#pragma once

#include <string>
#include <vector>

#include "virtual_finishing/dem/mesh.hpp"
#include "virtual_finishing/dem/types.hpp"

namespace vf::predict {

class SurfaceGrid {
 public:
  SurfaceGrid() = default;  // an empty grid (no cells)

  // Builds the grid of `region` of `mesh`. The plane normal n is the area-weighted mean of the
  // region's triangle normals; u is the body x axis projected into the plane (the body y axis
  // when n is along x), v = n x u. The origin is the lower corner of the region's bounding
  // rectangle in (u, v), so for a workpiece's measured face (+z) u = x and the u coordinate is
  // x_w = x + cube_edge/2. A cell's area is the area of the region's triangles inside it
  // (clipped), so edge cells of a face that is not a whole number of cells are partial.
  // Throws ConfigError naming the mesh and region for an unknown or empty region, and for a
  // region that is not planar: a normal more than max_normal_deviation_deg from the mean, or
  // triangles in different parallel planes.
  static SurfaceGrid from_region(const vf::dem::TriangleMesh& mesh, const std::string& region, double cell_size,
                                 double max_normal_deviation_deg = 1.0);

  const std::string& region() const { return region_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  int cells() const { return columns_ * rows_; }
  double cell_size() const { return cell_size_; }                 // m
  double width() const { return width_; }                         // m, extent of the region along u
  double height() const { return height_; }                       // m, extent along v
  vf::dem::Vec3 origin() const { return origin_; }                // m, body frame, in the plane
  vf::dem::Vec3 u_axis() const { return u_; }
  vf::dem::Vec3 v_axis() const { return v_; }
  vf::dem::Vec3 normal() const { return n_; }
  int index(int column, int row) const { return row * columns_ + column; }
  double cell_area(int column, int row) const { return area_[index(column, row)]; }  // m^2
  const std::vector<double>& cell_areas() const { return area_; }  // m^2, index row * columns + column
  double total_area() const;                                       // m^2

  // The cell (row * columns + column) of a body-frame point: the cell with area nearest to the
  // point, if the point lies within plane_tolerance of that cell (3D distance: along the normal
  // and, for points just beyond the region's edge, in the plane); -1 otherwise.
  int cell_of(const vf::dem::Vec3& p, double plane_tolerance) const;

 private:
  std::string region_;
  int columns_ = 0, rows_ = 0;
  double cell_size_ = 0.0, width_ = 0.0, height_ = 0.0;
  vf::dem::Vec3 origin_ = vf::dem::Vec3::Zero();
  vf::dem::Vec3 u_ = vf::dem::Vec3::UnitX(), v_ = vf::dem::Vec3::UnitY(), n_ = vf::dem::Vec3::UnitZ();
  std::vector<double> area_;
};

}  // namespace vf::predict
