// Saved states of a Simulation in HDF5: Simulation::save_state() and load_state().
//
// Layout: one group per part, datasets named after the member they hold, vectors of Vec3 as
// n × 3 doubles (quaternions n × 4), scalars as attributes of the root group. Everything the
// time loop reads is saved — also the neighbour lists and force arrays — so that a loaded
// state continues bit for bit.

#include <dem/simulation.h>

#include <deal.II/base/exceptions.h>

#include <hdf5.h>

#include <cstring>
#include <type_traits>

namespace interlock::dem
{
  using dealii::ExcMessage;

  namespace
  {
    // 2: bonds; 3: rolling moments in the contact memory; 4: adaptive skin; 5: softening bond laws
    constexpr int format_version = 5;

    template <typename T>
    hid_t h5_type()
    {
      if constexpr (std::is_same_v<T, double>)
        return H5T_NATIVE_DOUBLE;
      else if constexpr (std::is_same_v<T, std::uint64_t>)
        return H5T_NATIVE_UINT64;
      else if constexpr (std::is_same_v<T, std::uint32_t>)
        return H5T_NATIVE_UINT32;
      else
      {
        static_assert(std::is_same_v<T, std::uint8_t>, "unsupported dataset type");
        return H5T_NATIVE_UINT8;
      }
    }

    /**
     * Debian's HDF5 is built without its thread-safety option: one file at a time in the
     * process (the model–data loop runs simulations on threads, each loading a specimen).
     */
    std::mutex hdf5_mutex;

    /** An open HDF5 file with typed 2-D datasets (rows × columns) and scalar attributes. */
    class StateFile
    {
    public:
      StateFile(const std::string &path, const bool write)
        : lock_(hdf5_mutex)
        , path_(path)
      {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors are reported by us, with the file
        id_ = write ? H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT) :
                      H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        AssertThrow(id_ >= 0, ExcMessage("Cannot " + std::string(write ? "create" : "open") +
                                         " the saved state '" + path + "'" +
                                         (write ? ": check that the directory exists and is writable." :
                                                  ": check the path; it must be an HDF5 file written by Interlock.")));
      }
      ~StateFile() { H5Fclose(id_); }
      StateFile(const StateFile &) = delete;
      StateFile &operator=(const StateFile &) = delete;

      template <typename T>
      void write(const std::string &name, const T *data, const std::size_t rows, const hsize_t columns)
      {
        const hsize_t dims[2] = {rows, columns};
        const hid_t   space   = H5Screate_simple(2, dims, nullptr);
        const hid_t   set = H5Dcreate2(id_, name.c_str(), h5_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        const bool    ok  = set >= 0 && (rows == 0 || H5Dwrite(set, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
        if (set >= 0)
          H5Dclose(set);
        H5Sclose(space);
        AssertThrow(ok, ExcMessage("Writing '" + name + "' to '" + path_ + "' failed (disk full?)."));
      }

      template <typename T>
      void write(const std::string &name, const std::vector<T> &v)
      {
        if constexpr (std::is_arithmetic_v<T>)
          write(name, v.data(), v.size(), 1);
        else
        {
          static_assert(sizeof(T) % sizeof(double) == 0, "records are written as doubles");
          write(name, reinterpret_cast<const double *>(v.data()), v.size(), sizeof(T) / sizeof(double));
        }
      }

      template <typename T>
      void read(const std::string &name, T *data, const std::size_t rows, const hsize_t columns)
      {
        const hid_t set = H5Dopen2(id_, name.c_str(), H5P_DEFAULT);
        AssertThrow(set >= 0, ExcMessage("The saved state '" + path_ + "' has no dataset '" + name +
                                         "': it is not a complete Interlock state (or from another version)."));
        const hid_t space = H5Dget_space(set);
        hsize_t     dims[2] = {0, 0};
        const int   rank    = H5Sget_simple_extent_dims(space, dims, nullptr);
        H5Sclose(space);
        const bool shape_ok = rank == 2 && dims[0] == rows && dims[1] == columns;
        const bool ok = shape_ok && (rows == 0 || H5Dread(set, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
        H5Dclose(set);
        AssertThrow(ok, ExcMessage("The dataset '" + name + "' in '" + path_ + "' has " + std::to_string(dims[0]) +
                                   " x " + std::to_string(dims[1]) + " entries, expected " + std::to_string(rows) +
                                   " x " + std::to_string(columns) + " (or could not be read): the file is damaged."));
      }

      /** Rows of dataset @p name (for sizing before read()). */
      std::size_t rows(const std::string &name)
      {
        const hid_t set = H5Dopen2(id_, name.c_str(), H5P_DEFAULT);
        AssertThrow(set >= 0, ExcMessage("The saved state '" + path_ + "' has no dataset '" + name +
                                         "': it is not a complete Interlock state (or from another version)."));
        const hid_t space   = H5Dget_space(set);
        hsize_t     dims[2] = {0, 0};
        H5Sget_simple_extent_dims(space, dims, nullptr);
        H5Sclose(space);
        H5Dclose(set);
        return dims[0];
      }

      template <typename T>
      void read(const std::string &name, std::vector<T> &v)
      {
        v.resize(rows(name));
        if constexpr (std::is_arithmetic_v<T>)
          read(name, v.data(), v.size(), 1);
        else
          read(name, reinterpret_cast<double *>(v.data()), v.size(), sizeof(T) / sizeof(double));
      }

      /** Scalars: a 1 × 1 dataset under /scalars (attributes are awkward for uint64). */
      template <typename T>
      void write_scalar(const std::string &name, const T value)
      {
        write("scalars/" + name, &value, 1, 1);
      }
      template <typename T>
      T read_scalar(const std::string &name)
      {
        T value{};
        read("scalars/" + name, &value, 1, 1);
        return value;
      }

      void group(const std::string &name)
      {
        const hid_t g = H5Gcreate2(id_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        AssertThrow(g >= 0, ExcMessage("Cannot create group '" + name + "' in '" + path_ + "'."));
        H5Gclose(g);
      }

      /** Strings as uint8 rows, one dataset per string list: lengths and concatenated bytes. */
      void write_strings(const std::string &name, const std::vector<std::string> &strings)
      {
        std::vector<std::uint32_t> length;
        std::vector<std::uint8_t>  bytes;
        for (const std::string &s : strings)
        {
          length.push_back(static_cast<std::uint32_t>(s.size()));
          bytes.insert(bytes.end(), s.begin(), s.end());
        }
        write(name + "_length", length);
        write(name + "_bytes", bytes);
      }
      std::vector<std::string> read_strings(const std::string &name)
      {
        std::vector<std::uint32_t> length;
        std::vector<std::uint8_t>  bytes;
        read(name + "_length", length);
        read(name + "_bytes", bytes);
        std::vector<std::string> out;
        std::size_t              at = 0;
        for (const std::uint32_t l : length)
        {
          AssertThrow(at + l <= bytes.size(), ExcMessage("The strings '" + name + "' in '" + path_ + "' are damaged."));
          out.emplace_back(bytes.begin() + at, bytes.begin() + at + l);
          at += l;
        }
        return out;
      }

      const std::string &path() const { return path_; }

    private:
      std::lock_guard<std::mutex> lock_; ///< held while the file is open (first member: released last)
      std::string path_;
      hid_t       id_ = -1;
    };

    /** The motion enum as bytes and back. */
    std::vector<std::uint8_t> as_bytes(const std::vector<SphereSet::Motion> &m)
    {
      std::vector<std::uint8_t> b(m.size());
      for (std::size_t i = 0; i < m.size(); ++i)
        b[i] = static_cast<std::uint8_t>(m[i]);
      return b;
    }
  } // namespace

  void Simulation::save_state(const std::string &path) const
  {
    AssertThrow(is_set_up_, ExcMessage("Simulation::save_state(): call setup() (or load_state()) first."));
    StateFile f(path, true);
    for (const char *g : {"scalars", "spheres", "clumps", "shapes", "walls", "pairs", "wall_contacts", "bonds", "attached"})
      f.group(g);

    f.write_scalar("format_version", static_cast<std::uint32_t>(format_version));
    f.write_scalar("time_s", time_);
    f.write_scalar("step", step_);
    f.write_scalar("n_rebuilds", n_rebuilds_);
    f.write_scalar("skin_m", skin_);
    f.write_scalar("skin_max_m", settings_.skin);
    f.write_scalar("step_at_rebuild", step_at_rebuild_);
    f.write_scalar("wall_travel_since_rebuild_m", wall_travel_since_rebuild_);
    f.write_scalar("displacement_bound_m", displacement_bound_);
    f.write_scalar("initial_energy_J", initial_energy_);
    f.write_scalar("dissipated_friction_J", dissipated_friction_);
    f.write_scalar("dissipated_viscous_J", dissipated_viscous_);
    f.write_scalar("dissipated_local_J", dissipated_local_);
    f.write_scalar("work_by_walls_J", work_by_walls_);
    f.write_scalar("released_by_breakage_J", released_by_breakage_);
    f.write_scalar("bonds_broke", static_cast<std::uint8_t>(bonds_broke_));

    const SphereSet &s = spheres_;
    f.write("spheres/global_id", s.global_id);
    f.write("spheres/body", s.body);
    f.write("spheres/material", s.material);
    f.write("spheres/motion", as_bytes(s.motion));
    f.write("spheres/clump", s.clump);
    f.write("spheres/body_offset", s.body_offset);
    f.write("spheres/radius", s.radius);
    f.write("spheres/mass", s.mass);
    f.write("spheres/inv_mass", s.inv_mass);
    f.write("spheres/inv_inertia", s.inv_inertia);
    f.write("spheres/position", s.position);
    f.write("spheres/velocity", s.velocity);
    f.write("spheres/angular_velocity", s.angular_velocity);
    f.write("spheres/force", s.force);
    f.write("spheres/torque", s.torque);
    f.write("spheres/position_at_rebuild", s.position_at_rebuild);

    const ClumpSet &c = clumps_;
    f.write("clumps/global_id", c.global_id);
    f.write("clumps/shape", c.shape);
    f.write("clumps/mass", c.mass);
    f.write("clumps/inv_mass", c.inv_mass);
    f.write("clumps/principal_inertia", c.principal_inertia);
    f.write("clumps/position", c.position);
    f.write("clumps/velocity", c.velocity);
    f.write("clumps/orientation", c.orientation);
    f.write("clumps/angular_momentum", c.angular_momentum);
    f.write("clumps/force", c.force);
    f.write("clumps/torque", c.torque);
    f.write("clumps/member_offset", c.member_offset);
    f.write("clumps/member", c.member);

    // Shapes: members concatenated, with rows per shape.
    std::vector<std::uint32_t> shape_offset{0};
    std::vector<Vec3>          member_offset, principal, centroid;
    std::vector<double>        member_radius, volume, solid_volume, error;
    std::vector<Quaternion>    frame;
    std::vector<std::string>   names;
    for (const ClumpBody &b : shapes_)
    {
      member_offset.insert(member_offset.end(), b.member_offset.begin(), b.member_offset.end());
      member_radius.insert(member_radius.end(), b.member_radius.begin(), b.member_radius.end());
      shape_offset.push_back(static_cast<std::uint32_t>(member_radius.size()));
      volume.push_back(b.volume);
      solid_volume.push_back(b.solid_volume);
      error.push_back(b.relative_error);
      principal.push_back(b.principal_moments);
      centroid.push_back(b.template_centroid);
      frame.push_back(b.body_to_template);
      names.push_back(b.name);
    }
    f.write("shapes/offset", shape_offset);
    f.write("shapes/member_offset", member_offset);
    f.write("shapes/member_radius", member_radius);
    f.write("shapes/volume", volume);
    f.write("shapes/solid_volume", solid_volume);
    f.write("shapes/relative_error", error);
    f.write("shapes/principal_moments", principal);
    f.write("shapes/template_centroid", centroid);
    f.write("shapes/body_to_template", frame);
    f.write_strings("shapes/name", names);

    std::vector<std::uint8_t> wall_shape, wall_orthogonal;
    std::vector<Vec3>         wall_vertices, wall_vectors, wall_motion;
    std::vector<double>       wall_work;
    std::vector<std::string>  wall_names;
    for (const Wall &w : walls_)
    {
      const Wall::Geometry g = w.geometry();
      wall_shape.push_back(static_cast<std::uint8_t>(g.shape));
      wall_orthogonal.push_back(g.orthogonal);
      wall_vertices.insert(wall_vertices.end(), g.vertices.begin(), g.vertices.end());
      wall_vectors.insert(wall_vectors.end(), {g.normal, g.e1_scaled, g.e2_scaled});
      wall_motion.insert(wall_motion.end(), {w.velocity, w.force, w.moment, w.displacement});
      wall_work.push_back(w.work_on_spheres);
      wall_names.push_back(w.name);
    }
    f.write("walls/shape", wall_shape);
    f.write("walls/orthogonal", wall_orthogonal);
    f.write("walls/vertices", wall_vertices);
    f.write("walls/normal_e1_e2", wall_vectors);
    f.write("walls/velocity_force_moment_displacement", wall_motion);
    f.write("walls/work_on_spheres", wall_work);
    f.write("walls/displacement_at_rebuild", wall_displacement_at_rebuild_);
    f.write_strings("walls/name", wall_names);

    f.write("pairs/offset", pair_offset_);
    f.write("pairs/partner", pair_partner_);
    f.write("pairs/owner", pair_owner_);
    f.write("pairs/xi", pair_xi_);
    f.write("pairs/force", pair_force_);
    f.write("pairs/active", pair_active_);
    f.write("pairs/memory", pair_memory_);
    f.write("pairs/partner_offset", partner_offset_);
    f.write("pairs/partner_pair", partner_pair_);
    f.write("wall_contacts/offset", wall_offset_);
    f.write("wall_contacts/wall", wall_index_);
    f.write("wall_contacts/xi", wall_xi_);
    f.write("wall_contacts/force", wall_force_);
    f.write("wall_contacts/point", wall_point_);
    f.write("wall_contacts/memory", wall_memory_);

    f.write("bonds/laws", bond_laws_);
    f.write("bonds/a", bonds_.a);
    f.write("bonds/b", bonds_.b);
    f.write("bonds/law", bonds_.law);
    f.write("bonds/group", bonds_.group);
    f.write("bonds/rib", bonds_.rib);
    f.write("bonds/section", bonds_.section);
    f.write("bonds/rest_length", bonds_.rest_length);
    f.write("bonds/state", bonds_.state.to_vector());
    f.write("bonds/intact", bonds_.intact);
    f.write("bonds/load", bonds_.load.to_vector());
    std::vector<std::uint32_t> attached_sphere, attached_wall;
    for (const auto &[i, w] : attached_)
    {
      attached_sphere.push_back(i);
      attached_wall.push_back(w);
    }
    f.write("attached/sphere", attached_sphere);
    f.write("attached/wall", attached_wall);
  }

  int Simulation::saved_state_version() { return format_version; }

  void Simulation::load_state(const std::string &path)
  {
    StateFile f(path, false);
    const auto version = f.read_scalar<std::uint32_t>("format_version");
    AssertThrow(version == format_version,
                ExcMessage("The saved state '" + path + "' has format version " + std::to_string(version) +
                           "; this Interlock reads version " + std::to_string(format_version) + "."));
    time_                      = f.read_scalar<double>("time_s");
    step_                      = f.read_scalar<std::uint64_t>("step");
    n_rebuilds_                = f.read_scalar<std::uint64_t>("n_rebuilds");
    skin_                      = f.read_scalar<double>("skin_m");
    settings_.skin             = f.read_scalar<double>("skin_max_m");
    step_at_rebuild_           = f.read_scalar<std::uint64_t>("step_at_rebuild");
    wall_travel_since_rebuild_ = f.read_scalar<double>("wall_travel_since_rebuild_m");
    displacement_bound_        = f.read_scalar<double>("displacement_bound_m");
    initial_energy_            = f.read_scalar<double>("initial_energy_J");
    dissipated_friction_       = f.read_scalar<double>("dissipated_friction_J");
    dissipated_viscous_        = f.read_scalar<double>("dissipated_viscous_J");
    dissipated_local_          = f.read_scalar<double>("dissipated_local_J");
    work_by_walls_             = f.read_scalar<double>("work_by_walls_J");
    released_by_breakage_      = f.read_scalar<double>("released_by_breakage_J");
    bonds_broke_               = f.read_scalar<std::uint8_t>("bonds_broke") != 0;

    SphereSet &s = spheres_;
    f.read("spheres/global_id", s.global_id);
    f.read("spheres/body", s.body);
    f.read("spheres/material", s.material);
    std::vector<std::uint8_t> motion;
    f.read("spheres/motion", motion);
    s.motion.resize(motion.size());
    for (std::size_t i = 0; i < motion.size(); ++i)
    {
      AssertThrow(motion[i] <= 3, ExcMessage("The saved state '" + path + "' has an unknown sphere motion."));
      s.motion[i] = static_cast<SphereSet::Motion>(motion[i]);
    }
    f.read("spheres/clump", s.clump);
    f.read("spheres/body_offset", s.body_offset);
    f.read("spheres/radius", s.radius);
    f.read("spheres/mass", s.mass);
    f.read("spheres/inv_mass", s.inv_mass);
    f.read("spheres/inv_inertia", s.inv_inertia);
    f.read("spheres/position", s.position);
    f.read("spheres/velocity", s.velocity);
    f.read("spheres/angular_velocity", s.angular_velocity);
    f.read("spheres/force", s.force);
    f.read("spheres/torque", s.torque);
    f.read("spheres/position_at_rebuild", s.position_at_rebuild);
    for (const std::size_t n : {s.global_id.size(), s.body.size(), s.material.size(), s.clump.size(),
                                s.body_offset.size(), s.mass.size(), s.inv_mass.size(), s.inv_inertia.size(),
                                s.position.size(), s.velocity.size(), s.angular_velocity.size(),
                                s.force.size(), s.torque.size(), s.position_at_rebuild.size()})
      AssertThrow(n == s.radius.size(),
                  ExcMessage("The sphere arrays in '" + path + "' differ in length: the file is damaged."));

    ClumpSet &c = clumps_;
    f.read("clumps/global_id", c.global_id);
    f.read("clumps/shape", c.shape);
    f.read("clumps/mass", c.mass);
    f.read("clumps/inv_mass", c.inv_mass);
    f.read("clumps/principal_inertia", c.principal_inertia);
    f.read("clumps/position", c.position);
    f.read("clumps/velocity", c.velocity);
    f.read("clumps/orientation", c.orientation);
    f.read("clumps/angular_momentum", c.angular_momentum);
    f.read("clumps/force", c.force);
    f.read("clumps/torque", c.torque);
    f.read("clumps/member_offset", c.member_offset);
    f.read("clumps/member", c.member);
    c.members_consecutive = false; // until the next rebuild looks

    std::vector<std::uint32_t> shape_offset;
    std::vector<Vec3>          member_offset, principal, centroid;
    std::vector<double>        member_radius, volume, solid_volume, error;
    std::vector<Quaternion>    frame;
    f.read("shapes/offset", shape_offset);
    f.read("shapes/member_offset", member_offset);
    f.read("shapes/member_radius", member_radius);
    f.read("shapes/volume", volume);
    f.read("shapes/solid_volume", solid_volume);
    f.read("shapes/relative_error", error);
    f.read("shapes/principal_moments", principal);
    f.read("shapes/template_centroid", centroid);
    f.read("shapes/body_to_template", frame);
    const std::vector<std::string> names = f.read_strings("shapes/name");
    shapes_.clear();
    shape_bounding_radius_.clear();
    for (std::size_t k = 0; k + 1 < shape_offset.size(); ++k)
    {
      ClumpBody b;
      b.name = names.at(k);
      b.member_offset.assign(member_offset.begin() + shape_offset[k], member_offset.begin() + shape_offset[k + 1]);
      b.member_radius.assign(member_radius.begin() + shape_offset[k], member_radius.begin() + shape_offset[k + 1]);
      b.volume            = volume.at(k);
      b.solid_volume      = solid_volume.at(k);
      b.relative_error    = error.at(k);
      b.principal_moments = principal.at(k);
      b.template_centroid = centroid.at(k);
      b.body_to_template  = frame.at(k);
      shapes_.push_back(b);
      shape_bounding_radius_.push_back(b.bounding_radius());
    }

    std::vector<std::uint8_t> wall_shape, wall_orthogonal;
    std::vector<Vec3>         wall_vertices, wall_vectors, wall_motion;
    std::vector<double>       wall_work;
    f.read("walls/shape", wall_shape);
    f.read("walls/orthogonal", wall_orthogonal);
    f.read("walls/vertices", wall_vertices);
    f.read("walls/normal_e1_e2", wall_vectors);
    f.read("walls/velocity_force_moment_displacement", wall_motion);
    f.read("walls/work_on_spheres", wall_work);
    f.read("walls/displacement_at_rebuild", wall_displacement_at_rebuild_);
    const std::vector<std::string> wall_names = f.read_strings("walls/name");
    const std::size_t              n_walls    = wall_shape.size();
    AssertThrow(wall_vertices.size() == 4 * n_walls && wall_vectors.size() == 3 * n_walls &&
                  wall_motion.size() == 4 * n_walls && wall_work.size() == n_walls && wall_names.size() == n_walls,
                ExcMessage("The wall arrays in '" + path + "' differ in length: the file is damaged."));
    walls_.clear();
    for (std::size_t w = 0; w < n_walls; ++w)
    {
      Wall::Geometry g{static_cast<Wall::Shape>(wall_shape[w]),
                       {{wall_vertices[4 * w], wall_vertices[4 * w + 1], wall_vertices[4 * w + 2], wall_vertices[4 * w + 3]}},
                       wall_vectors[3 * w],
                       wall_vectors[3 * w + 1],
                       wall_vectors[3 * w + 2],
                       wall_orthogonal[w] != 0};
      Wall wall            = Wall::from_geometry(g, wall_names[w]);
      wall.velocity        = wall_motion[4 * w];
      wall.force           = wall_motion[4 * w + 1];
      wall.moment          = wall_motion[4 * w + 2];
      wall.displacement    = wall_motion[4 * w + 3];
      wall.work_on_spheres = wall_work[w];
      walls_.push_back(wall);
    }

    f.read("pairs/offset", pair_offset_);
    f.read("pairs/partner", pair_partner_);
    f.read("pairs/owner", pair_owner_);
    f.read("pairs/xi", pair_xi_);
    f.read("pairs/force", pair_force_);
    f.read("pairs/active", pair_active_);
    f.read("pairs/memory", pair_memory_);
    f.read("pairs/partner_offset", partner_offset_);
    f.read("pairs/partner_pair", partner_pair_);
    f.read("wall_contacts/offset", wall_offset_);
    f.read("wall_contacts/wall", wall_index_);
    f.read("wall_contacts/xi", wall_xi_);
    f.read("wall_contacts/force", wall_force_);
    f.read("wall_contacts/point", wall_point_);
    f.read("wall_contacts/memory", wall_memory_);
    const std::size_t n = s.radius.size();
    AssertThrow(pair_offset_.size() == n + 1 && partner_offset_.size() == n + 1 && wall_offset_.size() == n + 1 &&
                  c.member_offset.size() == c.mass.size() + 1,
                ExcMessage("The contact lists in '" + path + "' do not match its " + std::to_string(n) +
                           " spheres: the file is damaged."));

    f.read("bonds/laws", bond_laws_);
    f.read("bonds/a", bonds_.a);
    f.read("bonds/b", bonds_.b);
    f.read("bonds/law", bonds_.law);
    f.read("bonds/group", bonds_.group);
    f.read("bonds/rib", bonds_.rib);
    f.read("bonds/section", bonds_.section);
    f.read("bonds/rest_length", bonds_.rest_length);
    std::vector<BondState> bond_state;
    std::vector<BondLoad>  bond_load;
    f.read("bonds/state", bond_state);
    f.read("bonds/intact", bonds_.intact);
    f.read("bonds/load", bond_load);
    bonds_.state.assign(bond_state);
    bonds_.load.assign(bond_load);
    const std::size_t n_bonds = bonds_.a.size();
    bool bonds_ok = bonds_.b.size() == n_bonds && bonds_.law.size() == n_bonds && bonds_.group.size() == n_bonds &&
                    bonds_.rib.size() == n_bonds && bonds_.section.size() == n_bonds &&
                    bonds_.rest_length.size() == n_bonds && bonds_.state.size() == n_bonds &&
                    bonds_.intact.size() == n_bonds && bonds_.load.size() == n_bonds;
    for (std::size_t k = 0; bonds_ok && k < n_bonds; ++k)
      bonds_ok = bonds_.a[k] < n && bonds_.b[k] < n && bonds_.law[k] < bond_laws_.size();
    AssertThrow(bonds_ok, ExcMessage("The bond arrays in '" + path + "' are inconsistent: the file is damaged."));
    bonds_.coefficients.resize(n_bonds); // every record is set below
    for (std::size_t k = 0; k < n_bonds; ++k)
      bonds_.coefficients.set(k, intact_coefficients(BondCoefficients::of(bond_laws_[bonds_.law[k]], bonds_.section[k],
                                                                          s.radius[bonds_.a[k]], s.radius[bonds_.b[k]],
                                                                          bonds_.rest_length[k]),
                                                     bonds_.intact[k]));
    std::vector<std::uint32_t> attached_sphere, attached_wall;
    f.read("attached/sphere", attached_sphere);
    f.read("attached/wall", attached_wall);
    AssertThrow(attached_sphere.size() == attached_wall.size(),
                ExcMessage("The wall attachments in '" + path + "' are inconsistent: the file is damaged."));
    attached_.clear();
    for (std::size_t k = 0; k < attached_sphere.size(); ++k)
    {
      AssertThrow(attached_sphere[k] < n && attached_wall[k] < walls_.size(),
                  ExcMessage("The wall attachments in '" + path + "' are inconsistent: the file is damaged."));
      attached_.emplace_back(attached_sphere[k], attached_wall[k]);
    }
    index_bonds();
    index_moving_fixed();

    check_time_step();
    is_set_up_ = true;
  }
} // namespace interlock::dem
