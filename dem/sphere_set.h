#ifndef interlock_dem_sphere_set_h
#define interlock_dem_sphere_set_h

#include <dem/vec3.h>

#include <cstdint>
#include <vector>

namespace interlock::dem
{
  /**
   * All spheres of a DEM system as a structure of arrays, indexed by local index. Local indices
   * change when the spheres are re-sorted for memory locality; the global id does not, and is
   * what output, contact history hand-over and (later) MPI exchange use.
   *
   * A free sphere is its own body (body == global id). A clump member belongs to the body of its
   * clump (body == the clump's global id) and moves with it; geogrids are free
   * spheres joined by bonds (see BondSet).
   */
  struct SphereSet
  {
    /** How a sphere moves: integrated on its own, held to a prescribed velocity (zero: still),
     * carried by its clump, or carried by a wall (Simulation::attach_to_wall(): it moves with
     * the wall, step by step, even when the wall's velocity changes). */
    enum class Motion : std::uint8_t
    {
      free,
      fixed,
      clump_member,
      on_wall
    };
    static constexpr std::uint32_t no_clump = 0xffffffffu;

    std::vector<std::uint64_t> global_id;
    std::vector<std::uint64_t> body;
    std::vector<std::uint8_t>  material;  ///< index into the contact-law table
    std::vector<Motion>        motion;
    std::vector<std::uint32_t> clump;     ///< local index in the ClumpSet, or no_clump
    std::vector<Vec3>          body_offset; ///< clump members: centre in the body frame (m)
    std::vector<double>        radius;    ///< m
    /** kg; a clump member carries none (its clump has the mass of the union volume) */
    std::vector<double>        mass;
    /** 1/kg, 0 for fixed spheres; a member has its clump's (the effective mass of contacts) */
    std::vector<double>        inv_mass;
    std::vector<double>        inv_inertia; ///< 1/(kg m²), solid sphere I = (2/5) m r²; 0 if not free
    std::vector<Vec3>          position;  ///< m
    std::vector<Vec3>          velocity;  ///< m/s
    std::vector<Vec3>          angular_velocity; ///< rad/s
    std::vector<Vec3>          force;     ///< N, total of the last step
    std::vector<Vec3>          torque;    ///< N m, total of the last step
    std::vector<Vec3>          position_at_rebuild; ///< for the Verlet-skin criterion

    std::size_t size() const { return position.size(); }

    /** Append a solid sphere of @p density (kg/m³). Returns its local index. */
    std::size_t add(std::uint64_t global_id, const Vec3 &position, double radius, double density,
                    const Vec3 &velocity = {}, const Vec3 &angular_velocity = {},
                    std::uint8_t material = 0);

    /**
     * Hold sphere @p i to the constant @p prescribed_velocity (m/s; zero: fixed in place): it
     * is not integrated and has infinite mass in contacts and bonds; its force is the reaction.
     */
    void fix(std::size_t i, const Vec3 &prescribed_velocity = {});

    /** Make sphere @p i a member of clump @p clump_index (body @p body_id) of mass @p clump_mass
     * at @p offset in the clump's body frame. */
    void make_member(std::size_t i, std::uint32_t clump_index, std::uint64_t body_id,
                     double clump_mass, const Vec3 &offset);

    /** Reorder: new local index k holds what was at @p order[k]. */
    void permute(const std::vector<std::uint32_t> &order);

    /** Reserve storage for @p n spheres. */
    void reserve(std::size_t n);

    /** Memory held by the arrays (bytes). */
    std::size_t memory_consumption() const;
  };
} // namespace interlock::dem

#endif
