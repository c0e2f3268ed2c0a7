#pragma once
// Fractures: 2-D polylines and 3-D planar polygons (discs, rectangles), and
// the FractureSet that answers "does this bond cross a fracture?" fast.
#include <optional>
#include <utility>
#include <vector>

#include "core/vec.hpp"
#include "fractures/geometry.hpp"

namespace hfdem {

// A 2-D fracture: a polyline through `points` (z ignored) with an initial
// (mechanical = hydraulic) aperture e0.
struct Fracture2D {
  std::vector<Vec3> points;
  double aperture = 0.0;  // e0
  int set = -1;           // the generator set it came from (-1: none)

  double length() const;
  // Bounding box in xy.
  std::pair<Vec3, Vec3> bounds() const;
};

// A straight 2-D fracture from a to b.
Fracture2D straight_fracture(const Vec3& a, const Vec3& b, double aperture, int set = -1);

enum class PlaneShape { disc, rectangle };

// A 3-D planar fracture: a disc (radius) or a rectangle (half-lengths along
// axis_u and axis_v = normal x axis_u), centred at `centre`.
struct Fracture3D {
  PlaneShape shape = PlaneShape::disc;
  Vec3 centre;
  Vec3 normal{0, 0, 1};  // unit
  Vec3 axis_u{1, 0, 0};  // unit, in the plane
  double half_u = 0.0;   // radius of a disc; half-length along axis_u of a rectangle
  double half_v = 0.0;   // half-length along axis_v (rectangle)
  double aperture = 0.0;
  int set = -1;

  static Fracture3D disc(const Vec3& centre, const Vec3& normal, double radius, double aperture);
  // `axis` is projected into the plane; a zero projection picks any in-plane axis.
  static Fracture3D rectangle(const Vec3& centre, const Vec3& normal, const Vec3& axis, double length_u,
                              double length_v, double aperture);

  Vec3 axis_v() const { return cross(normal, axis_u); }
  double signed_distance(const Vec3& p) const { return dot(normal, p - centre); }
  // Is a point of the plane inside the shape (within tol)?
  bool contains_in_plane(const Vec3& p, double tol = 0.0) const;
  // Where the segment a-b crosses the fracture, if it does. The endpoints are
  // classified by the sign of their signed distance, with 0 counted as the
  // positive side, so a bond that only touches the plane from the positive
  // side does not cross and one lying in the plane never does.
  std::optional<Vec3> segment_crossing(const Vec3& a, const Vec3& b) const;
  // Outline as a closed polygon (a disc as a regular polygon of n vertices).
  std::vector<Vec3> outline(int disc_vertices = 48) const;
  std::pair<Vec3, Vec3> bounds() const;
  double area() const;
};

// Intersection trace of two planar fractures: the piece of the line where
// the two planes meet that lies inside both shapes (nullopt if none or if the
// planes are parallel).
std::optional<std::pair<Vec3, Vec3>> intersection_trace(const Fracture3D& f, const Fracture3D& g);

// Does segment a-b cross the 2-D fracture edge p-q (xy)? Same side convention
// as Fracture3D::segment_crossing: a point on the fracture line counts as
// lying on its left (positive) side; the fracture edge itself is closed.
bool segment_crosses_edge_xy(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& q);

// A fixed collection of fractures with a bin index for segment queries.
// Immutable after construction, so crosses() may be called from many threads.
class FractureSet {
 public:
  FractureSet() = default;
  // cell_size <= 0 picks a bin size from the fracture count and extent.
  explicit FractureSet(std::vector<Fracture2D> fractures_2d, std::vector<Fracture3D> fractures_3d = {},
                       double cell_size = 0.0);

  const std::vector<Fracture2D>& fractures_2d() const { return f2_; }
  const std::vector<Fracture3D>& fractures_3d() const { return f3_; }
  std::size_t size() const { return f2_.size() + f3_.size(); }
  bool empty() const { return size() == 0; }

  // Does the segment between two particle centres cross any fracture?
  // 2-D fractures are tested in the xy plane, 3-D ones in space.
  bool crosses(const Vec3& a, const Vec3& b) const;
  // Index of one crossed 2-D fracture (or -1); of one crossed 3-D fracture.
  int crossed_2d(const Vec3& a, const Vec3& b) const;
  int crossed_3d(const Vec3& a, const Vec3& b) const;

 private:
  struct Edge {
    Vec3 p, q;
    int fracture;
  };
  void index_2d(double cell_size);
  void index_3d(double cell_size);

  std::vector<Fracture2D> f2_;
  std::vector<Fracture3D> f3_;
  std::vector<Edge> edges_;
  BinGrid grid2_, grid3_;
};

}  // namespace hfdem
