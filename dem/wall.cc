#include <dem/wall.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>

namespace interlock::dem
{
  namespace
  {
    Vec3 unit_normal_of(const Vec3 &a, const Vec3 &b, const Vec3 &c, const std::string &name)
    {
      const Vec3   n   = cross(b - a, c - a);
      const double len = norm(n);
      AssertThrow(len > 1e-12 * norm_square(b - a) + 1e-300,
                  dealii::ExcMessage("Wall '" + name +
                                     "' is degenerate: its corners are collinear or coincide. "
                                     "Give three corners that span a plane."));
      return (1. / len) * n;
    }

  } // namespace

  /** Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 2005, §5.1.5). */
  Vec3 closest_point_on_triangle(const Vec3 &p, const Vec3 &a, const Vec3 &b, const Vec3 &c)
  {
    const Vec3   ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0. && d2 <= 0.)
      return a;
    const Vec3   bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0. && d4 <= d3)
      return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0. && d1 >= 0. && d3 <= 0.)
      return a + (d1 / (d1 - d3)) * ab;
    const Vec3   cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0. && d5 <= d6)
      return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0. && d2 >= 0. && d6 <= 0.)
      return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0. && (d4 - d3) >= 0. && (d5 - d6) >= 0.)
      return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double denom = 1. / (va + vb + vc);
    return a + (vb * denom) * ab + (vc * denom) * ac;
  }

  Wall Wall::triangle(const Vec3 &a, const Vec3 &b, const Vec3 &c, const std::string &name)
  {
    Wall w;
    w.name        = name;
    w.shape_      = Shape::triangle;
    w.vertices_   = {{a, b, c, a}};
    w.normal_     = unit_normal_of(a, b, c, name);
    return w;
  }

  Wall Wall::deformable_triangle(const Vec3 &a, const Vec3 &b, const Vec3 &c, const std::string &name)
  {
    Wall w        = triangle(a, b, c, name);
    w.deformable_ = true;
    return w;
  }

  std::array<double, 3> Wall::barycentric_weights(const Vec3 &p) const
  {
    // Ericson 2005, §3.4: the weights of the projection of p onto the plane of a, b, c.
    const Vec3   v0 = vertices_[1] - vertices_[0], v1 = vertices_[2] - vertices_[0], v2 = p - vertices_[0];
    const double d00 = dot(v0, v0), d01 = dot(v0, v1), d11 = dot(v1, v1);
    const double d20 = dot(v2, v0), d21 = dot(v2, v1);
    const double inv = 1. / (d00 * d11 - d01 * d01);
    std::array<double, 3> w;
    w[1] = std::max(0., (d11 * d20 - d01 * d21) * inv);
    w[2] = std::max(0., (d00 * d21 - d01 * d20) * inv);
    w[0] = std::max(0., 1. - (d11 * d20 - d01 * d21) * inv - (d00 * d21 - d01 * d20) * inv);
    const double sum = w[0] + w[1] + w[2];
    return {{w[0] / sum, w[1] / sum, w[2] / sum}};
  }

  void Wall::move_vertices(const double dt)
  {
    set_vertices(vertices_[0] + dt * vertex_velocity[0], vertices_[1] + dt * vertex_velocity[1],
                 vertices_[2] + dt * vertex_velocity[2]);
  }

  void Wall::set_vertices(const Vec3 &a, const Vec3 &b, const Vec3 &c)
  {
    Assert(deformable_, dealii::ExcMessage("Wall::set_vertices: wall '" + name + "' is not deformable."));
    const std::array<Vec3, 3> next{{a, b, c}};
    for (unsigned int k = 0; k < 3; ++k)
      vertex_displacement[k] += next[k] - vertices_[k];
    vertices_ = {{a, b, c, a}};
    normal_   = unit_normal_of(a, b, c, name);
  }

  Wall Wall::parallelogram(const Vec3 &a, const Vec3 &b, const Vec3 &c, const std::string &name)
  {
    Wall w;
    w.name      = name;
    w.shape_    = Shape::parallelogram;
    w.vertices_ = {{a, b, b + c - a, c}};
    w.normal_   = unit_normal_of(a, b, c, name);
    const Vec3 e1 = b - a, e2 = c - a;
    w.e1_scaled_  = (1. / norm_square(e1)) * e1;
    w.e2_scaled_  = (1. / norm_square(e2)) * e2;
    w.orthogonal_ = std::abs(dot(e1, e2)) <= 1e-12 * std::sqrt(norm_square(e1) * norm_square(e2));
    return w;
  }

  Vec3 Wall::closest_point_general(const Vec3 &p) const
  {
    if (shape_ == Shape::triangle)
      return closest_point_on_triangle(p, vertices_[0], vertices_[1], vertices_[2]);
    // A skew parallelogram: clamping in skew edge coordinates is not the Euclidean closest
    // point, so take the closer of its two triangles.
    const Vec3 q1 = closest_point_on_triangle(p, vertices_[0], vertices_[1], vertices_[2]);
    const Vec3 q2 = closest_point_on_triangle(p, vertices_[0], vertices_[2], vertices_[3]);
    return norm_square(p - q1) <= norm_square(p - q2) ? q1 : q2;
  }

  void Wall::translate(const Vec3 &d)
  {
    for (Vec3 &v : vertices_)
      v += d;
    displacement += d;
  }

  Vec3 Wall::centroid() const
  {
    Vec3 c;
    for (unsigned int k = 0; k < n_vertices(); ++k)
      c += vertices_[k];
    return (1. / n_vertices()) * c;
  }

  double Wall::area() const
  {
    const double tri = 0.5 * norm(cross(vertices_[1] - vertices_[0], vertices_[2] - vertices_[0]));
    return shape_ == Shape::triangle ? tri : 2. * tri;
  }

  std::vector<Wall> box_walls(const Vec3 &lo, const Vec3 &hi)
  {
    return {Wall::parallelogram({lo.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {lo.x, lo.y, hi.z}, "-x"),
            Wall::parallelogram({hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, lo.y, hi.z}, "+x"),
            Wall::parallelogram({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, "-y"),
            Wall::parallelogram({lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, hi.z}, "+y"),
            Wall::parallelogram({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, "-z"),
            Wall::parallelogram({lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, "+z")};
  }
} // namespace interlock::dem
