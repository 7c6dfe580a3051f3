#ifndef interlock_dem_output_h
#define interlock_dem_output_h

#include <dem/simulation.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace interlock::dem
{
  /**
   * Writes the particle and wall state as VTK XML unstructured grids (.vtu, base64 binary) and
   * keeps a ParaView time series (.pvd) for each (bonds too, when there are any). Open `particles.pvd` in ParaView and apply a
   * Glyph filter (sphere, scale by "radius", factor 2) to see the spheres.
   */
  class VtuSeriesWriter
  {
  public:
    /** Files go to @p directory, named particles_NNNNN.vtu and walls_NNNNN.vtu. */
    explicit VtuSeriesWriter(const std::string &directory);

    /** Write one snapshot of @p simulation and update the .pvd files. */
    void write(const Simulation &simulation);

    /** The .pvd files list @p origin + Simulation::time() (s): a run whose clock starts elsewhere. */
    void set_time_origin(const double origin) { time_origin_ = origin; }

    /** Also write the sphere–sphere contacts (force chains, write_contacts_vtu()) as contacts.pvd. */
    void set_write_contacts(const bool write) { write_contacts_ = write; }

    /** The .pvd files, for renaming when a run fails. */
    std::vector<std::string> series_files() const;

  private:
    std::string                             directory_;
    unsigned int                            index_ = 0;
    bool                                    write_contacts_ = false;
    double                                  time_origin_ = 0.;
    std::vector<std::pair<double, std::string>> particle_files_, wall_files_, bond_files_, contact_files_;
  };

  /**
   * Write the sphere–sphere contacts of @p simulation as a .vtu of lines between the centres
   * of the two spheres (force chains: in ParaView, *Tube* scaled by normal_force), with cell
   * data normal_force (N), force (N, on the first sphere), overlap (m) and geogrid (1 when a
   * sphere of the pair is not a clump member, e.g. a geogrid sphere).
   */
  void write_contacts_vtu(const std::string &path, const Simulation &simulation);

  /** Write a .pvd collection of (time, file) pairs. */
  void write_pvd(const std::string &path, const std::vector<std::pair<double, std::string>> &files);

  /** Write the spheres of @p simulation as a .vtu. */
  void write_particles_vtu(const std::string &path, const Simulation &simulation);

  /**
   * Write the bonds of @p simulation as a .vtu of lines between the bonded sphere centres, with
   * cell data normal_force (N, tension positive), shear_force, twisting_moment, bending_moment,
   * tensile_stress_ratio and shear_stress_ratio (stress over strength), strain, broken, group
   * and rib.
   */
  void write_bonds_vtu(const std::string &path, const Simulation &simulation);

  /** Write the walls of @p simulation as a .vtu (polygons, with force per wall). */
  void write_walls_vtu(const std::string &path, const Simulation &simulation);

  /**
   * A CSV time series with a fixed header: each column names its unit (`time_s`, `fx_N`).
   * Rows are flushed as written, so a long run can be watched.
   */
  class CsvSeries
  {
  public:
    CsvSeries(const std::string &path, const std::vector<std::string> &columns);
    void add_row(const std::vector<double> &values);
    const std::string &path() const { return path_; }
    void close() { file_.close(); }

  private:
    std::string   path_;
    std::size_t   n_columns_;
    std::ofstream file_;
  };
} // namespace interlock::dem

#endif
