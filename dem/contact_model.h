#ifndef interlock_dem_contact_model_h
#define interlock_dem_contact_model_h

#include <dem/contact_laws.h>

#include <string>
#include <vector>

namespace interlock::dem
{
  /** The contact laws a system can use; one is chosen per system at setup. */
  enum class ContactLawKind
  {
    linear,
    hertz_mindlin
  };

  /**
   * The contact law of a system and its parameters per material pair: sphere–sphere laws in an
   * n_materials × n_materials table, sphere–wall laws per sphere material. Only the table of
   * the chosen law is filled. The time loop is compiled once per law and reads the table
   * without virtual calls.
   */
  struct ContactModel
  {
    ContactLawKind               kind        = ContactLawKind::linear;
    unsigned int                 n_materials = 1;
    std::vector<LinearSpring>    linear_sphere, linear_wall;
    std::vector<HertzMindlin>    hertz_sphere, hertz_wall;
    std::vector<ElasticMaterial> elastic; ///< per sphere material (Hertz: time step)

    /** One sphere material, linear springs (dashpots as set in each LinearSpring's damping). */
    static ContactModel linear(const LinearSpring &sphere_sphere, const LinearSpring &sphere_wall);

    /**
     * A linear model of one material (the grains, material 0) with a geogrid as material 1:
     * grain–geogrid and geogrid–geogrid contacts use @p geogrid, geogrid–wall contacts the
     * grains' wall law.
     */
    static ContactModel linear_with_geogrid(const LinearSpring &grain, const LinearSpring &geogrid,
                                            const LinearSpring &grain_wall);

    /** One sphere material, Hertz–Mindlin; wall young = 0 makes walls rigid. */
    static ContactModel hertz_mindlin(const ElasticMaterial &particle, const ElasticMaterial &wall,
                                      double friction_sphere, double friction_wall,
                                      double restitution_sphere, double restitution_wall);

    std::string name() const;
  };
} // namespace interlock::dem

#endif
