#ifndef interlock_dem_specimen_h
#define interlock_dem_specimen_h

#include <dem/clump.h>
#include <dem/simulation.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace interlock::dem
{
  /**
   * The levelled lower layer of a two-layer preparation (SpecimenParameters::layer_top), kept so
   * that specimens of the same grains that differ only in what is placed on it (a study's
   * geogrids and its unreinforced control) share it exactly, and it is prepared once.
   */
  struct LowerLayer
  {
    std::vector<ClumpBody>  body;          ///< grains kept, at rest after tamping
    std::vector<Vec3>       position;
    std::vector<Quaternion> orientation;
    std::vector<double>     upper;         ///< diameters (m) of the grains left for the upper layer
    std::mt19937_64         rng;           ///< the generator after the lower layer
    double                  simulated_time = 0.; ///< s
    std::size_t             n_struck_off = 0;
    double                  tamped_to = 0., tamping_stress = 0.;
    /** What it was prepared for: prepare_specimen() refuses it for other grains. */
    std::vector<double> diameters;
    double              layer_top = 0.;
    std::uint32_t       seed = 0;
    Vec3                box_lo, box_hi;
  };

  /**
   * What a specimen is made of and how it is prepared (SI units). See prepare_specimen().
   */
  struct SpecimenParameters
  {
    Vec3 box_lo, box_hi;            ///< the container (m); the top face is the compaction platen
    double generation_height = 0.;  ///< grains are generated in [lo.z, lo.z + this] (m); 0: 2 × box height
    std::vector<ClumpBody> shapes;  ///< grain shapes (any size: each grain is scaled to its diameter)
    std::vector<double> diameters;  ///< equivalent-sphere diameter of each grain (m), e.g. from a grading
    double density = 2100.;         ///< grain density ρ_s (kg/m³); the seed study's value
    double deposition_friction = 0.1; ///< grain–grain friction while depositing
    /**
     * Grain–grain friction while the tamper and the platen compact (unset: the deposition
     * friction). A deposit at a higher friction is looser, so that every specimen can be
     * compacted to one target porosity: the platen only compacts and cannot loosen a deposit.
     */
    std::optional<double> compaction_friction;
    /** Target porosity n; 0: as deposited (the platen is only brought into contact). */
    double target_porosity = 0.;
    double max_platen_stress = 50e3; ///< Pa: give up compaction beyond this
    double platen_speed = 0.05;      ///< m/s while lowering
    double rest_criterion = 1e-6;    ///< at rest when E_kin < this × N m̄ g d̄
    double max_time = 10.;           ///< s of simulated time for the whole preparation
    std::uint32_t seed = 1;          ///< positions, orientations and shape choice
    /**
     * Prepare in two layers, the lower one levelled at this height (m, absolute), as the lab
     * fills a shear box: the grains of the lower layer (the same grading; the level's share of
     * the mass by its fraction of the box height, and layer_overfill more) are deposited; those
     * whose centre lies above the level are struck off; the top wall tamps the rest down to the
     * level (or until it carries max_platen_stress); grains still reaching above the level join
     * the upper layer, which is generated above and deposited onto it. Unset: one deposit, or
     * with obstacles the level is their lowest point.
     */
    std::optional<double> layer_top;
    double layer_overfill = 0.1;     ///< the lower layer's extra mass, struck off and tamped away
    /** A lower layer prepared earlier for the same grains, level and box (SpecimenReport::lower_layer): reused, not prepared again. */
    std::shared_ptr<const LowerLayer> lower_layer;
    /**
     * Fixed spheres (m) placed on the levelled lower layer (layer_top), e.g. a geogrid at the
     * shear plane; grains of that layer reaching into one move to the upper layer
     * (SpecimenReport::n_moved_up), which is deposited onto and through them. They stay in the
     * prepared specimen as fixed spheres of material 0 (global ids 0 … n − 1; the grains' ids
     * follow).
     */
    std::vector<Vec3>   obstacle_centre;
    std::vector<double> obstacle_radius;
  };

  /** What a preparation achieved. */
  struct SpecimenReport
  {
    std::size_t n_grains = 0, n_spheres = 0;
    double      porosity = 0.;           ///< 1 − V_solid / (A h), h from floor to platen
    double      deposited_porosity = 0.; ///< the same with the platen just above the deposit, before compaction
    double      dry_unit_weight = 0.;    ///< (1 − n) ρ_s g (N/m³)
    double      coordination_number = 0.; ///< grain–grain contacts per grain (2 N_c / N)
    double      height = 0.;             ///< m, floor to platen
    double      platen_stress = 0.;      ///< Pa, at the end
    double      deposition_time = 0., compaction_time = 0., total_time = 0.; ///< s simulated
    bool        layered    = false;      ///< prepared in two layers (SpecimenParameters::layer_top)
    double      layer_top = 0.;          ///< m, the level of the lower layer's top (absolute z)
    double      tamped_to = 0.;          ///< m, where the tamping wall stopped (the level, or above it when it carried max_platen_stress)
    double      tamping_stress = 0.;     ///< Pa on the tamping wall when it stopped
    std::size_t n_lower = 0;             ///< grains kept in the lower layer
    std::size_t n_struck_off = 0;        ///< grains of the lower layer's deposit whose centre lay above the level
    std::size_t n_moved_up = 0;          ///< further grains of it reaching above the level after tamping, or into an obstacle
    std::shared_ptr<const LowerLayer> lower_layer; ///< the lower layer used, for SpecimenParameters::lower_layer of the next specimen
    std::string summary() const;         ///< a few lines for people
  };

  /**
   * Prepare a specimen of rigid clumps in a box: (1) random sequential addition of the grains,
   * largest first, at uniformly random orientations (Shoemake 1992), without overlap of their
   * bounding spheres, in the generation region; (2) deposition under gravity with reduced
   * grain–grain friction (denser packings for lower friction, the usual PFC practice) until at
   * rest; (3) the top platen is lowered at constant speed until the porosity measured from its
   * height reaches the target (or, with no target, until it carries the grains' contact);
   * (4) the friction of @p model is restored, the specimen settles under the held platen, and
   * the platen follows it down until it carries the grains again (1 % of their weight). In two
   * layers (SpecimenParameters::layer_top, or obstacles), steps 1–2 run for the lower layer,
   * which is struck off and tamped to its level, and again for the grains above.
   *
   * @p model is the final contact model (its sphere–sphere friction is replaced by the
   * deposition friction for step 2 and by the compaction friction, the tamping included, for
   * step 3); @p settings the time loop's. @p progress, if given,
   * receives a line now and then.
   *
   * Throws, naming the parameter, if the grains do not fit the generation region, if the
   * target is not reached below max_platen_stress ("unreachable", with the porosity reached),
   * or if max_time runs out.
   */
  std::unique_ptr<Simulation> prepare_specimen(const SpecimenParameters &parameters, const ContactModel &model,
                                               const SimulationSettings &settings, SpecimenReport &report,
                                               const std::function<void(const std::string &)> &progress = {});

  /** Solid volume of the system: each clump's solid (template) volume, and every sphere outside a clump (a geogrid's too). */
  double solid_volume(const Simulation &simulation);

  /** Porosity of the grains below the top wall (walls()[5] of box_walls()) in the box: 1 − solid_volume / box volume. */
  double platen_porosity(const Simulation &simulation, const Vec3 &box_lo, const Vec3 &box_hi);

  /**
   * Whether a member sphere of clump @p clump of @p simulation reaches into one of the spheres
   * (@p centre, @p radius): centres closer than the sum of the radii less @p slack × the
   * smaller radius (slack 0: any overlap; a small slack lets touching contacts pass).
   */
  bool clump_reaches_into(const Simulation &simulation, std::size_t clump, const std::vector<Vec3> &centre,
                          const std::vector<double> &radius, double slack = 0.);

  /** Grain–grain (body–body) contacts per grain, counting each touching pair of bodies once; fixed spheres are no grains. */
  double body_coordination_number(const Simulation &simulation);

  /** A uniformly distributed random rotation from three uniform numbers in [0, 1) (Shoemake 1992). */
  Quaternion uniform_rotation(double u1, double u2, double u3);
} // namespace interlock::dem

#endif
