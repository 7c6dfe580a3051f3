#ifndef interlock_dem_clump_h
#define interlock_dem_clump_h

#include <dem/quaternion.h>
#include <dem/shape/clump_shape.h>
#include <dem/vec3.h>

#include <string>
#include <vector>

namespace interlock::dem
{
  /**
   * Volume, centroid and second moments of the union of a clump shape's spheres (in the frame
   * of its source, see ClumpShape in dem/shape/clump_shape.h), per unit density
   * (overlaps counted once), with the integration's error estimate.
   *
   * The integral runs over columns parallel to z on an n × n grid in x–y: along each column
   * the union of the spheres' chords is exact (merged intervals), so only the 2-D midpoint rule
   * in x–y is approximate. The grid is refined (n doubled) until the volume and the principal
   * moments change by less than the tolerance between refinements; the last change is the
   * reported error estimate (conservative: the midpoint error falls about 2–3× per doubling).
   */
  struct UnionMassProperties
  {
    double       volume = 0.;          ///< m³
    Vec3         centroid;             ///< m, template frame
    double       inertia[3][3] = {};   ///< ∫ (|r|² δ_ij − r_i r_j) dV about the centroid (m⁵)
    double       relative_error = 0.;  ///< estimate, for volume and principal moments
    unsigned int resolution = 0;       ///< columns per side of the final grid
  };

  /**
   * Union mass properties of @p shape to a relative error @p tolerance (stops with an error
   * naming the template if 2048 columns per side do not reach it).
   */
  UnionMassProperties union_mass_properties(const ClumpShape &shape, double tolerance = 1e-3);

  /**
   * A clump shape prepared for the time loop: members in the body frame (origin at the
   * centroid, axes along the principal axes of inertia, right-handed, moments ascending), and
   * the orientation of the body frame in the shape's frame.
   *
   * Mass: a sphere fill from inside a scanned grain holds less volume than the grain (70–90 %
   * for 8–20 spheres, docs/shapes.md). The grain's mass is that of its solid volume — the
   * source surface's where known, else the union's — and the moments are the union's scaled by
   * solid_volume / volume (same distribution of mass, the right total).
   */
  struct ClumpBody
  {
    std::string         name;
    std::vector<Vec3>   member_offset;  ///< body frame (m)
    std::vector<double> member_radius;  ///< m
    double              volume = 0.;    ///< m³ of the union
    double              solid_volume = 0.; ///< m³ that carries the grain's mass
    Vec3                principal_moments;  ///< per unit density, ascending (m⁵)
    Quaternion          body_to_template;   ///< orientation of the principal frame
    Vec3                template_centroid;  ///< m
    double              relative_error = 0.; ///< of volume and moments (UnionMassProperties)

    /** Largest distance from the centroid to a member surface (m). */
    double bounding_radius() const;
    /**
     * Upper bounds of q·I⁻¹q (m²/(kg m²)), q = c × f̂ the torque of a unit force f̂ at a contact
     * point c on a member's surface, for principal moments @p moments (kg m², in this body's
     * frame): the body's rotational compliance to one contact, for the two kinds of contact
     * force. A normal force acts along the member's surface normal, through its centre p, so
     * q = p × f̂; a tangential force acts anywhere on the surface. For each member the component
     * of q about principal axis a is bounded by the distance d_a from that axis (of p, or of the
     * member's surface), and |q| by the distance from the centroid (|p|, or |p| + r); the
     * largest Σ q_a²/I_a under both bounds fills the most compliant axes first. The tangential
     * bound is never more than bounding_radius()²/I_min, and much less for elongated grains,
     * whose members lie near their long (least-inertia) axis.
     */
    struct TorqueCompliance
    {
      double normal = 0., tangential = 0.;
    };
    TorqueCompliance torque_compliance(const Vec3 &moments) const;
    /**
     * The critical time step of this body of @p mass (kg) and principal moments @p moments
     * (kg m²) against contacts of stiffness @p kn (normal) and @p kt (tangential), N/m: the
     * smaller of translation √(M / max(k_n, k_t)) and rotation √(1 / max(k_n q_n, k_t q_t)),
     * q from torque_compliance(). @p rotational, if given, says whether rotation set it.
     */
    double critical_step(double mass, const Vec3 &moments, double kn, double kt, bool *rotational = nullptr) const;
    /** Diameter of the sphere of the solid volume (m). */
    double equivalent_diameter() const;
  };

  /** Mass properties and principal frame of @p shape (see union_mass_properties()). */
  ClumpBody make_clump_body(const ClumpShape &shape, double tolerance = 1e-3);

  /** @p shape scaled about its centroid by @p factor (> 0): lengths ×f, volumes ×f³, moments ×f⁵. */
  ClumpBody scaled(const ClumpBody &shape, double factor);
} // namespace interlock::dem

#endif
