#ifndef interlock_dem_shape_sphere_fill_h
#define interlock_dem_shape_sphere_fill_h

#include <dem/shape/clump_shape.h>
#include <dem/shape/surface_mesh.h>

#include <cstdint>
#include <string>
#include <vector>

namespace interlock::dem
{
  /** Parameters of fill_with_spheres(). */
  struct SphereFillParameters
  {
    /** Stop when this many spheres are placed (1..1000). */
    unsigned int max_spheres = 20;
    /**
     * Stop earlier once the fraction of the solid's voxels outside every sphere is at most this
     * (0: fill to max_spheres). Inscribed spheres never reach the corners of an angular grain,
     * so tolerances below ≈ 0.05 need many spheres.
     */
    double volume_tolerance = 0.;
    /** No sphere smaller than this radius relative to the equivalent-sphere diameter (≥ 0). */
    double min_radius = 0.;
    /** Voxels across the equivalent-sphere diameter (10..200); cost grows with its cube. */
    unsigned int resolution = 40;
    /** Points sampled on the mesh surface for the deviation figures (≥ 100). */
    unsigned int n_surface_samples = 4000;
    /** Seed of the surface sample points (the only random part). */
    std::uint64_t seed = 1;
    /**
     * After filling, inflate every radius by one common factor (≥ 1, bisection on the union
     * volume) so that the union has the volume of the mesh: the clump then carries the grain's
     * mass at the grain's density, at the price of spheres protruding through the flat faces.
     * Off by default: inscribed spheres, union volume below the mesh volume.
     */
    bool match_volume = false;
  };

  /**
   * Fill a closed surface with overlapping spheres for a DEM clump.
   *
   * Method: the solid is voxelised (voxel centres classified by the winding number along z
   * columns, with a tie rule that makes points on shared edges count once); every inside voxel
   * gets the exact distance to the surface (closest point on the nearest triangle, Ericson 2005,
   * "Real-Time Collision Detection" §5.1.5, through a bounding-volume tree), which is the radius
   * of the largest sphere centred there that stays inside. Spheres are then chosen greedily, each
   * the one that covers the most not-yet-covered solid voxels — greedy maximum coverage, with
   * the lazy evaluation of Minoux (1978) because coverage gains only shrink. Each chosen centre
   * is refined within its voxel to the largest inscribed radius. This is the Euclidean-map
   * approach of Angelidakis et al. (2021, SoftwareX 15:100735, "CLUMP") with the coverage
   * criterion their code leaves as a to-do in place of "largest remaining sphere"; like
   * Ferellec & McDowell (2010, Granular Matter 12:459–467) all spheres touch the surface from
   * inside, so the clump never protrudes (volume error ≤ 0, all surface deviation one-sided),
   * unless @p parameters.match_volume asks for the radii to be inflated to the mesh volume.
   *
   * Deterministic: the same mesh and parameters give the same spheres (only the surface sample
   * points for the fidelity report are random, from @p parameters.seed).
   *
   * The result is in the frame of @p mesh; its equivalent_diameter is the mesh's. Requires a
   * mesh that passes SurfaceMesh::validate() (checked).
   */
  ClumpShape fill_with_spheres(const SurfaceMesh &mesh, const SphereFillParameters &parameters = {});

  /**
   * Fidelity of any sphere set against @p mesh: exact mesh volume; union volume by integrating
   * the exact length of the union along z columns on a grid of ≈ 384 columns across
   * (uncertainty: the change from half that resolution); mean and maximum over @p n_samples
   * area-uniform random surface points (fixed @p seed) of |min_i (|p − c_i| − r_i)|, the
   * distance to the union surface: exact for points outside the union (all surface points, when
   * the spheres are inscribed); for points inside it, the depth in the deepest sphere, a lower
   * bound of the distance.
   */
  ShapeFidelity measure_fidelity(const SurfaceMesh &mesh, const std::vector<Vec3> &centres,
                                 const std::vector<double> &radii, unsigned int n_samples = 4000,
                                 std::uint64_t seed = 1);

  /**
   * Distance (m) from @p point to the surface @p mesh (unsigned; brute force over the
   * triangles, for checks and small meshes).
   */
  double distance_to_surface(const SurfaceMesh &mesh, const Vec3 &point);

  /**
   * True if @p point is inside the closed surface @p mesh (winding number of the triangles
   * around it, Jacobson et al. 2013 "Robust inside-outside segmentation using generalized
   * winding numbers"; brute force, for checks).
   */
  bool is_inside(const SurfaceMesh &mesh, const Vec3 &point);
} // namespace interlock::dem

#endif
