#ifndef interlock_dem_wall_h
#define interlock_dem_wall_h

#include <dem/vec3.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace interlock::dem
{
  /**
   * A finite planar wall: a triangle (vertices a, b, c) or a parallelogram/rectangle (corner a,
   * edges b − a and c − a). Spheres touch it only within its extent — the contact point is the
   * closest point of the polygon, so edges and corners act as such. Both faces are active.
   *
   * The wall moves rigidly with a prescribed velocity (m/s), or — a *deformable triangle*, the
   * coupled mode's image of an FE boundary face — each vertex with its own velocity: the
   * wall's velocity at a point is then the barycentric interpolation of the vertex velocities,
   * and the force of each contact is split onto the vertices by the same weights
   * (vertex_force). It accumulates the total contact force (N) that the spheres exert on it
   * and the moment (N·m) about its centroid, and the work done on the spheres by its motion (J).
   */
  class Wall
  {
  public:
    enum class Shape
    {
      triangle,
      parallelogram
    };

    Wall() = default;
    static Wall triangle(const Vec3 &a, const Vec3 &b, const Vec3 &c, const std::string &name = "");
    /** Corner @p a and its two neighbouring corners @p b and @p c; the fourth is b + c − a. */
    static Wall parallelogram(const Vec3 &a, const Vec3 &b, const Vec3 &c,
                              const std::string &name = "");

    /**
     * A triangle whose vertices move each with its own velocity (vertex_velocity), set by the
     * coupling from the FE solution. Its rigid-body `velocity` is not used.
     */
    static Wall deformable_triangle(const Vec3 &a, const Vec3 &b, const Vec3 &c,
                                    const std::string &name = "");

    bool deformable() const { return deformable_; }

    /**
     * Barycentric weights of the vertices for a point near a deformable triangle: those of its
     * projection onto the plane, negative ones set to 0 and the rest renormalised (a contact
     * point lies on the triangle up to half the overlap). They sum to 1.
     */
    std::array<double, 3> barycentric_weights(const Vec3 &p) const;

    /** The wall's velocity at the point @p p (m/s): uniform, or interpolated on a deformable triangle. */
    Vec3 velocity_at(const Vec3 &p) const
    {
      if (!deformable_)
        return velocity;
      const std::array<double, 3> w = barycentric_weights(p);
      return w[0] * vertex_velocity[0] + w[1] * vertex_velocity[1] + w[2] * vertex_velocity[2];
    }

    /** Deformable triangle: move each vertex by @p dt × its velocity. */
    void move_vertices(double dt);
    /** Deformable triangle: put the vertices at @p a, @p b, @p c (the FE positions, exactly). */
    void set_vertices(const Vec3 &a, const Vec3 &b, const Vec3 &c);

    /** Closest point of the wall to @p p. Inline for the common case, a box face. */
    Vec3 closest_point(const Vec3 &p) const
    {
      if (shape_ != Shape::parallelogram || !orthogonal_)
        return closest_point_general(p);
      const Vec3   ap = p - vertices_[0];
      const double s  = std::clamp(dot(ap, e1_scaled_), 0., 1.);
      const double t  = std::clamp(dot(ap, e2_scaled_), 0., 1.);
      return vertices_[0] + s * (vertices_[1] - vertices_[0]) + t * (vertices_[3] - vertices_[0]);
    }

    /** Translate by @p displacement (m). */
    void translate(const Vec3 &displacement);

    Shape       shape() const { return shape_; }
    const Vec3 &vertex(const unsigned int k) const { return vertices_[k]; }
    unsigned int n_vertices() const { return shape_ == Shape::triangle ? 3 : 4; }
    Vec3        centroid() const;
    /** Unit normal (b − a) × (c − a), normalised. */
    const Vec3 &unit_normal() const { return normal_; }
    double      area() const;

    std::string name;
    Vec3        velocity;        ///< prescribed translational velocity (m/s)
    Vec3        force;           ///< total force of the spheres on the wall, last step (N)
    Vec3        moment;          ///< about the centroid, last step (N·m)
    Vec3        displacement;    ///< accumulated translation since the start (m)
    double      work_on_spheres = 0.; ///< ∫ −F·v dt: work the moving wall did on the spheres (J)
    /** Deformable triangle: vertex velocities (m/s). */
    std::array<Vec3, 3> vertex_velocity{};
    /** Deformable triangle: the contact forces of the last step split onto the vertices (N); Σ = force. */
    std::array<Vec3, 3> vertex_force{};
    /**
     * Deformable triangle: Σ ½(F_k^s + F_k^{s+1}) Δt over the steps since the coupling last
     * reset it (N·s), the trapezoidal rule of the velocity Verlet kicks; the wall's work over
     * steps at constant vertex velocities is then Σ_k impulse_k·v_k exactly.
     */
    std::array<Vec3, 3> vertex_impulse{};
    /** Deformable triangle: accumulated displacement of each vertex since the start (m). */
    std::array<Vec3, 3> vertex_displacement{};

    /** Everything that defines the wall's geometry, bit for bit (for saved states). */
    struct Geometry
    {
      Shape               shape;
      std::array<Vec3, 4> vertices;
      Vec3                normal, e1_scaled, e2_scaled;
      bool                orthogonal;
    };
    Geometry geometry() const { return {shape_, vertices_, normal_, e1_scaled_, e2_scaled_, orthogonal_}; }
    static Wall from_geometry(const Geometry &g, const std::string &name)
    {
      Wall w;
      w.name = name, w.shape_ = g.shape, w.vertices_ = g.vertices, w.normal_ = g.normal;
      w.e1_scaled_ = g.e1_scaled, w.e2_scaled_ = g.e2_scaled, w.orthogonal_ = g.orthogonal;
      return w;
    }

  private:
    Vec3 closest_point_general(const Vec3 &p) const;

    Shape               shape_ = Shape::triangle;
    std::array<Vec3, 4> vertices_{}; ///< a, b, c and (parallelogram) b + c − a
    Vec3                normal_;
    // Parallelogram edges e1 = b − a, e2 = c − a scaled by 1/|e|² for the clamped projection,
    // and whether they are orthogonal (then the projection is the closest point).
    Vec3                e1_scaled_, e2_scaled_;
    bool                orthogonal_ = false;
    bool                deformable_ = false;
  };
  /** Closest point to @p p on the triangle a, b, c (Ericson 2005, Real-Time Collision
   * Detection, §5.1.5). */
  Vec3 closest_point_on_triangle(const Vec3 &p, const Vec3 &a, const Vec3 &b, const Vec3 &c);

  /**
   * The six faces of the axis-aligned box [lo, hi] as rectangles named -x, +x, -y, +y, -z, +z
   * (in that order).
   */
  std::vector<Wall> box_walls(const Vec3 &lo, const Vec3 &hi);
} // namespace interlock::dem

#endif
