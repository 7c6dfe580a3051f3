#ifndef interlock_dem_geogrid_h
#define interlock_dem_geogrid_h

#include <dem/vec3.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace interlock::dem
{
  /**
   * Dimensions of a geogrid product, as the `Geogrid` subsection of a `.prm` file gives them.
   * All lengths in m. Pure geometry: the bond and contact properties live elsewhere.
   *
   * Machine direction (MD) is the sheet's x axis, cross-machine direction (XMD) its y axis
   * (before the rotation of build_geogrid_sheet()).
   *
   * - Biaxial: nodes on a rectangular lattice, pitch_md() = aperture_md + rib_width,
   *   pitch_xmd() = aperture_xmd + rib_width; ribs along x and y between neighbouring nodes.
   * - Triaxial: nodes on a triangular lattice of node-to-node distance `pitch`, ribs at 0°, 60°
   *   and 120° to x; the apertures are equilateral triangles. pitch_md() = pitch (along a node
   *   row), pitch_xmd() = pitch √3/2 (between rows).
   *
   * One rib section (rib_width × rib_thickness) serves every rib direction.
   */
  struct GeogridGeometry
  {
    enum class Type
    {
      biaxial,
      triaxial
    };

    std::string name;                 ///< e.g. "BG1"; used in messages
    Type        type = Type::biaxial; ///< `Geogrid/Type`
    double aperture_md  = 0.; ///< m, biaxial: clear opening along MD (x), `Geogrid/Aperture MD`
    double aperture_xmd = 0.; ///< m, biaxial: clear opening across (y), `Geogrid/Aperture XMD`
    double pitch = 0.; ///< m, triaxial: node-to-node distance, `Geogrid/Pitch` (ignored for biaxial)
    double rib_width          = 0.; ///< m, in-plane width of a rib, `Geogrid/Rib width`
    double rib_thickness      = 0.; ///< m, out-of-plane depth of a rib, `Geogrid/Rib thickness`
    double junction_size      = 0.; ///< m, in-plane node size, `Geogrid/Junction size`
    double junction_thickness = 0.; ///< m, node thickness, `Geogrid/Junction thickness`
    /** m, `Geogrid/Rib sphere diameter`; 0: the area-equivalent diameter √(4 w t / π) of the
     * rib section (same cross-section area as the rib). */
    double rib_sphere_diameter = 0.;
    /** m, `Geogrid/Rib sphere spacing`: target centre spacing along a rib; 0: the rib sphere
     * diameter (touching spheres). The actual spacing is rib_sphere_spacing_on() of the rib. */
    double rib_sphere_spacing = 0.;
    std::vector<std::string> provenance; ///< where each number comes from, one line each

    /** Throws (dealii::ExcMessage naming the `Geogrid/...` entry, values in mm) for a
     * dimension that is not positive and finite where it must be, or a junction sphere that
     * does not fit between two nodes. */
    void validate() const;

    /** Node spacing along MD rows (m). */
    double pitch_md() const;
    /** Spacing of node rows across MD (m); for triaxial, the triangle height pitch √3/2. */
    double pitch_xmd() const;
    /** Diameter of a junction sphere (m): junction_thickness. */
    double junction_sphere_diameter() const;
    /** Diameter of a rib sphere (m): rib_sphere_diameter, or √(4 w t / π) when that is 0. */
    double rib_sphere_diameter_used() const;
    /** Target centre spacing along ribs (m): rib_sphere_spacing, or the rib sphere diameter
     * when that is 0. */
    double rib_sphere_spacing_target() const;
    /**
     * Rib spheres on a rib of centre-to-centre length @p rib_length (m), between its two
     * junction spheres: n = max(1, round(c / s)) with the clear length
     * c = rib_length − junction_sphere_diameter() and s = rib_sphere_spacing_target().
     */
    unsigned int n_rib_spheres(double rib_length) const;
    /** Actual centre spacing of neighbouring rib spheres on a rib of length @p rib_length (m):
     * c / n. The junction-to-first-rib-sphere centre distance is d_j / 2 + c / (2 n). */
    double rib_sphere_spacing_on(double rib_length) const;
  };

  /**
   * One of the shipped presets, "BG1", "BG2" or "TG1", the three geogrids of the seed study
   * (GSP 331; Biabani & Indraratna 2015). The seed gives no geogrid dimensions and which
   * commercial product each one is, is not known (shared/reference/literature.md, "Geogrid
   * products"); each preset takes a Tensar data sheet that fits its type and fills the gaps
   * with stated assumptions (see `provenance` and docs/geogrids.md):
   *
   * | Preset | like          | nodes (mm)        | rib w × t (mm)       | junction t (mm) | junction size (mm) |
   * |--------|---------------|-------------------|----------------------|-----------------|--------------------|
   * | BG1    | Tensar SS20   | pitch 39 × 39     | 2.2 × 1.1 (MD values)| 4.1             | 4.1 (assumed)      |
   * | BG2    | Tensar BX1100 | aperture 25 × 33  | 1.52 (assumed) × 0.76| 2.83 (assumed)  | 2.83 (assumed)     |
   * | TG1    | TriAx TX160   | pitch 40          | 1.1 × 1.8 (diagonal) | 3.1             | 3.1 (assumed)      |
   *
   * An unknown name throws, naming `Geogrid/Preset` and listing the three.
   */
  GeogridGeometry geogrid_preset(const std::string &name);

  /**
   * A geogrid sheet as spheres and the bonds between them, in the frame of the simulation.
   *
   * Layout: the junction spheres first (indices 0 … n_junctions() − 1), then the rib spheres,
   * rib by rib, in the order of `ribs`, each rib's spheres ordered from node_a to node_b.
   * Every rib gives the bond chain node_a – rib sphere – … – rib sphere – node_b, all its
   * bonds carrying its index in `ribs`: n_rib_spheres + 1 bonds per rib.
   */
  struct GeogridSheet
  {
    enum class Role : std::uint8_t
    {
      junction,
      rib
    };

    std::vector<Vec3>         centre;  ///< m
    std::vector<double>       radius;  ///< m
    std::vector<Role>         role;
    std::vector<std::uint8_t> on_edge; ///< 1: centre within the clamp width of the rectangle's boundary

    struct Bond
    {
      std::uint32_t a, b; ///< sphere indices
      std::uint32_t rib;  ///< index in `ribs`
    };
    std::vector<Bond> bonds;

    struct Rib
    {
      std::uint32_t node_a, node_b; ///< junction sphere indices
      Vec3          direction;      ///< unit vector from node_a to node_b
      double        length;         ///< m, centre-to-centre of the junction spheres
    };
    std::vector<Rib> ribs;

    std::size_t n_spheres() const { return centre.size(); }
    std::size_t n_junctions() const; ///< spheres with Role::junction (they come first)
    std::size_t n_bonds() const { return bonds.size(); }
    std::size_t n_ribs() const { return ribs.size(); }
  };

  /**
   * The sheet of @p g covering the closed rectangle [x0, x1] × [y0, y1] in the plane z = z0,
   * its MD along x rotated by @p angle (rad) about the z axis through the rectangle's centre.
   *
   * Placement (deterministic): the node lattice is placed point-symmetric about the
   * rectangle's centre, which is then a node, a rib midpoint or (biaxial) an aperture centre,
   * whichever of these candidates (in that order on ties) keeps the most nodes. Only nodes
   * whose centres lie in the rectangle are kept (a junction sphere may protrude by its radius),
   * and only ribs between two kept neighbouring nodes. The set of sphere centres is therefore
   * symmetric under the half-turn about the centre: the sheet is centred. At angle 0 a
   * biaxial sheet has ⌊W / pitch_md⌋ + 1 by ⌊H / pitch_xmd⌋ + 1 nodes.
   *
   * Spheres whose centres lie closer than @p clamp_width (m) to a side of the rectangle have
   * on_edge = 1 (none when clamp_width is 0).
   *
   * Throws for an invalid @p g (GeogridGeometry::validate()), an empty rectangle, a negative
   * clamp width, a non-finite angle, a rectangle that holds no complete rib, or one so large
   * for the pitch that it must be a unit error (mm given as m).
   */
  GeogridSheet build_geogrid_sheet(const GeogridGeometry &g,
                                   double                 x0,
                                   double                 x1,
                                   double                 y0,
                                   double                 y1,
                                   double                 z0,
                                   double                 clamp_width = 0.,
                                   double                 angle       = 0.);

  /**
   * @p sheet cut to the ribs that reach into the rectangle [x0, x1] × [y0, y1] (a rib sphere
   * or one of its two junctions with its centre inside), with their junctions; every kept
   * sphere whose centre lies outside the rectangle gets on_edge = 1. Build a sheet over a
   * rectangle larger than a box by a pitch and cut it to the box: the sheet then reaches
   * through the box's sides and is held beyond them, as the lab clamps a grid outside the
   * specimen. Sphere order (junctions first, then rib by rib), rib and bond order are kept.
   * Throws when no rib reaches into the rectangle.
   */
  GeogridSheet clamp_outside(const GeogridSheet &sheet, double x0, double x1, double y0, double y1);
} // namespace interlock::dem

#endif
