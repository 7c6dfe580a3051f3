#ifndef interlock_dem_particle_io_h
#define interlock_dem_particle_io_h

#include <dem/measurements.h>
#include <dem/vec3.h>

#include <string>
#include <vector>

namespace interlock::dem
{
  /** A sphere to be created: centre (m), radius (m), velocity (m/s). */
  struct SphereSeed
  {
    Vec3   position;
    double radius = 0.;
    Vec3   velocity;
  };

  /**
   * Read spheres from a CSV file with a header naming at least x, y, z, radius (m) and
   * optionally vx, vy, vz (m/s), in any order. Blank lines and lines starting with '#' are
   * skipped. Throws naming the file and line for a missing column, a non-number or a radius
   * that is not > 0.
   */
  std::vector<SphereSeed> read_spheres_csv(const std::string &path);

  /**
   * Write @p spheres as read_spheres_csv() reads them (x, y, z, radius, vx, vy, vz at 17
   * significant digits, so that they read back bitwise), under a '#' line @p comment: the
   * hand-over of a packing to another run (a coupled DEM zone) or another code. Throws naming
   * the file if it cannot be written.
   */
  void write_spheres_csv(const std::string &path, const std::vector<SphereSeed> &spheres,
                         const std::string &comment);

  /** Spheres of @p radius on a simple cubic lattice of @p spacing, whole spheres inside @p region. */
  std::vector<SphereSeed> lattice_spheres(const Box &region, double radius, double spacing);

  /**
   * @p count non-overlapping spheres with radii uniform in [r_min, r_max], placed at random
   * (random sequential addition, fixed @p seed) wholly inside @p region. Throws if they do not
   * fit after many attempts, saying how many were placed.
   */
  std::vector<SphereSeed> random_spheres(const Box &region, unsigned int count, double r_min,
                                         double r_max, unsigned int seed);
} // namespace interlock::dem

#endif
