#ifndef interlock_dem_shape_clump_shape_h
#define interlock_dem_shape_clump_shape_h

#include <dem/vec3.h>

#include <string>
#include <vector>

namespace interlock::dem
{
  /**
   * How well a set of spheres represents a closed surface (see fill_with_spheres() and
   * measure_fidelity()). Lengths in m, volumes in m³.
   */
  struct ShapeFidelity
  {
    double mesh_volume              = 0.; ///< m³, closed form from the surface
    double union_volume             = 0.; ///< m³, of the sphere union (overlaps once), quadrature
    double union_volume_uncertainty = 0.; ///< m³, |difference| between two quadrature resolutions
    double equivalent_diameter      = 0.; ///< m, (6 V_mesh / π)^(1/3)
    double mean_surface_deviation   = 0.; ///< m, mean distance from mesh surface points to the union
    double max_surface_deviation    = 0.; ///< m, largest such distance
    unsigned int n_surface_samples  = 0;  ///< points on the mesh surface used for the deviations

    /** (V_union − V_mesh) / V_mesh: negative when the spheres miss volume. */
    double volume_error() const { return mesh_volume > 0. ? union_volume / mesh_volume - 1. : 0.; }
    /** Mean surface deviation relative to the equivalent-sphere diameter. */
    double relative_mean_deviation() const { return mean_surface_deviation / equivalent_diameter; }
    /** Largest surface deviation relative to the equivalent-sphere diameter. */
    double relative_max_deviation() const { return max_surface_deviation / equivalent_diameter; }
  };

  /**
   * The shape of a clump: member spheres (possibly overlapping) in the frame of the surface they
   * were made from, with the size of that surface and a record of how well they fit it. This is
   * geometry only: mass properties of the union and the body frame are the clump's business.
   *
   * The size of a template is the equivalent-sphere diameter of its source surface (the
   * convention of the gradings, see grading.h); scaled_to_size() rescales it.
   */
  struct ClumpShape
  {
    std::string         name;
    std::vector<Vec3>   centres; ///< m
    std::vector<double> radii;   ///< m
    double              equivalent_diameter = 0.; ///< m, of the source surface
    ShapeFidelity       fidelity;
    /** Free-text lines on how the template was made (generator, seed, parameters, fill). */
    std::vector<std::string> provenance;

    unsigned int n_spheres() const { return static_cast<unsigned int>(radii.size()); }
  };

  /**
   * @p shape scaled about its frame origin so that its equivalent-sphere diameter is
   * @p equivalent_diameter (m, > 0): centres, radii and absolute fidelity figures scale
   * linearly (volumes with the cube); relative figures are unchanged.
   */
  ClumpShape scaled_to_size(const ClumpShape &shape, double equivalent_diameter);

  /**
   * Write the plain-text template format: `#` header lines `key = value` (name,
   * equivalent_diameter_m, n_spheres, the fidelity figures), the provenance lines as
   * `# source: ...`, then the CSV header `x_m,y_m,z_m,radius_m` and one sphere per line with 17
   * significant digits.
   */
  void write_clump_shape(const ClumpShape &shape, const std::string &path);

  /**
   * Read the format of write_clump_shape(). Required: the header line `x_m,y_m,z_m,radius_m`
   * and `# equivalent_diameter_m = <value>` before it; optional: the other keys (if
   * `n_spheres` is given it must match the rows). Blank lines and other `#` lines are allowed.
   * Throws naming the file and line for a missing file or key, a wrong header, a non-number, a
   * radius that is not > 0, a row count that disagrees with n_spheres, or no spheres.
   */
  ClumpShape read_clump_shape(const std::string &path);
} // namespace interlock::dem

#endif
