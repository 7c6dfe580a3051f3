#ifndef interlock_dem_shape_aggregate_generator_h
#define interlock_dem_shape_aggregate_generator_h

#include <dem/shape/clump_shape.h>
#include <dem/shape/sphere_fill.h>
#include <dem/shape/surface_mesh.h>

#include <cstdint>
#include <string>
#include <vector>

namespace interlock::dem
{
  /**
   * The convex hull of @p points (m) as a closed, outward-oriented triangle mesh (incremental
   * construction, points taken in the given order; points within 1e-12 of the size from a face
   * plane count as on it, so coplanar faces stay split into triangles). Only hull vertices are
   * kept. Throws if fewer than four points or all points (nearly) coplanar.
   */
  SurfaceMesh convex_hull(const std::vector<Vec3> &points, const std::string &name = "convex hull");

  /** Parameters of a generated angular aggregate. */
  struct AggregateParameters
  {
    double elongation = 0.7;  ///< requested I/L, in (0.2, 1]
    double flatness   = 0.7;  ///< requested S/I, in (0.2, 1]
    /**
     * Relative radial perturbation of the sampled points, in [0, 0.5]: each point on the
     * ellipsoid is moved to (1 + a ξ) times its radius, ξ uniform in [−1, 1]. With few points
     * the hull is faceted whatever a is; a raises the spread of facet sizes and edge angles.
     */
    double       angularity = 0.15;
    unsigned int n_points   = 40; ///< points sampled on the ellipsoid, 8..10000 (hull vertices ≤ this)
    std::uint64_t seed      = 1;
    double equivalent_diameter = 1.;  ///< m, size of the result (volume of a sphere of this diameter)
    double tolerance           = 1e-6; ///< accepted |achieved − requested| of I/L and S/I (sets converged)
  };

  /** A generated aggregate and what it achieved. */
  struct Aggregate
  {
    /** Convex hull in its principal frame: centroid at the origin, L along x, I along y, S along z. */
    SurfaceMesh         mesh;
    PrincipalExtents    achieved;      ///< measured L, I, S and the ratios
    double              sphericity = 0.; ///< Wadell, π^(1/3) (6V)^(2/3) / A
    unsigned int        iterations = 0;  ///< principal-axis stretches applied
    bool                converged  = false; ///< both ratios within the tolerance
    AggregateParameters parameters;
    /** One line: requested and achieved figures, seed, hull size. */
    std::string description() const;
  };

  /**
   * A random convex polyhedron for crushed-rock grains where no scans exist: n_points
   * directions uniform on the sphere (fixed seed) put on an ellipsoid with semi-axes
   * 1 : E : E F (E, F the requested ratios), perturbed radially by the angularity, and their
   * convex hull taken. The hull's principal extents (principal_extents()) differ from the
   * ellipsoid's, so the hull is then stretched along its principal axes to the requested ratios:
   * such a stretch keeps the axes principal and the polyhedron convex with the same faces, so
   * the ratios are met to round-off (a second stretch catches a change of axis order). Finally
   * it is scaled to the requested equivalent diameter in its principal frame.
   *
   * The mesh passes SurfaceMesh::validate(). Throws for parameters out of range.
   */
  Aggregate generate_aggregate(const AggregateParameters &parameters);

  /** One shipped template: an aggregate and how many spheres fill it. */
  struct TemplateSpecification
  {
    std::string         name; ///< file stem under data/templates/
    AggregateParameters aggregate;
    std::vector<unsigned int> sphere_counts; ///< one clump shape per count
  };

  /**
   * The library of generated crushed-basalt capping templates shipped in data/templates/
   * (docs/shapes.md gives the reasoning for the shapes): equant, typical, elongated, flat,
   * elongated-and-flat and very angular grains, each filled with 8 and 20 spheres.
   */
  std::vector<TemplateSpecification> capping_template_library();

  /**
   * Generate the aggregate of @p specification at unit equivalent diameter and fill it with
   * @p n_spheres spheres (fill resolution 40, fixed seeds); the result's provenance records
   * the generator parameters, seed and achieved shape. @p hull, if given, receives the mesh.
   */
  ClumpShape make_template(const TemplateSpecification &specification, unsigned int n_spheres,
                           SurfaceMesh *hull = nullptr);
} // namespace interlock::dem

#endif
