#ifndef interlock_dem_shear_box_h
#define interlock_dem_shear_box_h

#include <dem/vec3.h>

#include <array>
#include <cstdint>

namespace interlock::dem
{
  class Simulation;

  /**
   * The large-scale direct shear box of the seed study: length (x, the shear direction) ×
   * width (y) × height (z), split at mid-height into two equal halves (m). The upper half's
   * sides reach `clearance` above the top so that the specimen can dilate under the platen.
   * Two horizontal ledges of length `ledge` at the shear plane close the gaps that open while
   * shearing: one fixed to the lower half beyond its +x side (it carries the upper grains that
   * pass over the end of the lower box), one moving with the upper half beyond its −x side (it
   * holds down the lower grains the upper box uncovers) — as the plates of a lab box do.
   */
  struct ShearBoxGeometry
  {
    double length    = 0.3;
    double width     = 0.3;
    double height    = 0.2;
    double clearance = 0.05;
    double ledge     = 0.05; ///< m, at least the largest shear displacement
    /** m: the upper half's sides and ledge start this far above the shear plane, so that a
     * geogrid lying in the plane (spheres protruding by their radius) passes under them */
    double gap       = 0.;
    Vec3   origin; ///< the lower box's corner (x0, y0, z0)

    /** Throws naming the entry (`Shear box/Length`, …) for a non-positive dimension. */
    void validate() const;
    double shear_plane_z() const { return origin.z + 0.5 * height; }
  };

  /**
   * The walls of a shear box in a Simulation (indices into Simulation::walls()): the bottom,
   * the four sides of each half (−x, +x, −y, +y), the two ledges and the top platen.
   */
  struct ShearBox
  {
    ShearBoxGeometry             geometry;
    std::uint32_t                bottom = 0, platen = 0;
    std::uint32_t                lower_ledge = 0, upper_ledge = 0;
    std::array<std::uint32_t, 4> lower{}, upper{};

    /** Move the upper half (its sides and ledge, and the platen horizontally) at @p speed (m/s) along x;
     * the platen's vertical velocity (its servo's) is kept. */
    void set_shear_velocity(Simulation &simulation, double speed) const;
    /** Force of the grains on the upper half's sides and ledge along x (N): −τ A while shearing +x. */
    double upper_half_force_x(const Simulation &simulation) const;
    /** The same on the lower half's sides, ledge and bottom, and what its clamps hold (N): the
     * reaction, as a check. */
    double lower_half_force_x(const Simulation &simulation) const;
    /** How far the upper half has moved along x (m). */
    double shear_displacement(const Simulation &simulation) const;
  };

  /** Append the walls of @p geometry to @p simulation (before setup()). */
  ShearBox add_shear_box(Simulation &simulation, const ShearBoxGeometry &geometry);
} // namespace interlock::dem

#endif
