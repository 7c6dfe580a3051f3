#include <dem/output.h>

#include <dem/bond_statistics.h>

#include <deal.II/base/exceptions.h>

#include <cstdint>
#include <cstring>
#include <cstdio>
#include <iomanip>
#include <sstream>

namespace interlock::dem
{
  namespace
  {
    std::string base64(const unsigned char *data, const std::size_t n)
    {
      static const char *table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
      std::string        out;
      out.reserve(4 * ((n + 2) / 3));
      for (std::size_t i = 0; i < n; i += 3)
      {
        const std::uint32_t b0 = data[i];
        const std::uint32_t b1 = i + 1 < n ? data[i + 1] : 0;
        const std::uint32_t b2 = i + 2 < n ? data[i + 2] : 0;
        const std::uint32_t w  = (b0 << 16) | (b1 << 8) | b2;
        out += table[(w >> 18) & 63];
        out += table[(w >> 12) & 63];
        out += i + 1 < n ? table[(w >> 6) & 63] : '=';
        out += i + 2 < n ? table[w & 63] : '=';
      }
      return out;
    }

    /** A VTK binary DataArray payload: UInt32 byte count followed by the data, base64. */
    template <typename T>
    std::string encode(const std::vector<T> &values)
    {
      const auto                 n_bytes = static_cast<std::uint32_t>(values.size() * sizeof(T));
      std::vector<unsigned char> buffer(sizeof(std::uint32_t) + n_bytes);
      std::memcpy(buffer.data(), &n_bytes, sizeof(std::uint32_t));
      if (n_bytes > 0)
        std::memcpy(buffer.data() + sizeof(std::uint32_t), values.data(), n_bytes);
      return base64(buffer.data(), buffer.size());
    }

    template <typename T>
    const char *vtk_type();
    template <>
    const char *vtk_type<double>() { return "Float64"; }
    template <>
    const char *vtk_type<std::int64_t>() { return "Int64"; }
    template <>
    const char *vtk_type<std::uint8_t>() { return "UInt8"; }
    template <>
    const char *vtk_type<std::uint32_t>() { return "UInt32"; }

    template <typename T>
    void data_array(std::ostream &out, const std::string &name, const std::vector<T> &values,
                    const int n_components)
    {
      out << "        <DataArray type=\"" << vtk_type<T>() << "\" Name=\"" << name
          << "\" NumberOfComponents=\"" << n_components << "\" format=\"binary\">\n          "
          << encode(values) << "\n        </DataArray>\n";
    }

    std::vector<double> flatten(const std::vector<Vec3> &v)
    {
      std::vector<double> out;
      out.reserve(3 * v.size());
      for (const Vec3 &a : v)
        out.insert(out.end(), {a.x, a.y, a.z});
      return out;
    }

    std::ofstream open(const std::string &path)
    {
      std::ofstream out(path);
      AssertThrow(out, dealii::ExcMessage("Cannot write output file '" + path +
                                          "': check that Simulation/Output directory is writable."));
      return out;
    }

    std::string basename(const std::string &path)
    {
      const auto slash = path.find_last_of('/');
      return slash == std::string::npos ? path : path.substr(slash + 1);
    }
    /**
     * Open a .vtu of n = points.size() / 2 line cells, cell k from point 2k to 2k + 1: writes the
     * header, the points and the cells, and opens the CellData block (Scalars: @p scalars).
     */
    std::ofstream begin_lines_vtu(const std::string &path, const std::vector<Vec3> &points, const char *scalars)
    {
      const std::size_t         n = points.size() / 2;
      std::vector<std::int64_t> connectivity(2 * n), offsets(n);
      std::vector<std::uint8_t> types(n, 3); // VTK_LINE
      for (std::size_t k = 0; k < 2 * n; ++k)
        connectivity[k] = static_cast<std::int64_t>(k);
      for (std::size_t k = 0; k < n; ++k)
        offsets[k] = static_cast<std::int64_t>(2 * k + 2);
      std::ofstream out = open(path);
      out << "<?xml version=\"1.0\"?>\n"
          << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\">\n"
          << "  <UnstructuredGrid>\n"
          << "    <Piece NumberOfPoints=\"" << 2 * n << "\" NumberOfCells=\"" << n << "\">\n"
          << "      <Points>\n";
      data_array(out, "position", flatten(points), 3);
      out << "      </Points>\n      <Cells>\n";
      data_array(out, "connectivity", connectivity, 1);
      data_array(out, "offsets", offsets, 1);
      data_array(out, "types", types, 1);
      out << "      </Cells>\n      <CellData Scalars=\"" << scalars << "\">\n";
      return out;
    }

    /** Close what begin_lines_vtu() opened. */
    void end_lines_vtu(std::ostream &out)
    {
      out << "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    }
  } // namespace

  void write_particles_vtu(const std::string &path, const Simulation &simulation)
  {
    const SphereSet          &s = simulation.spheres();
    const std::size_t         n = s.size();
    std::vector<std::int64_t> connectivity(n), offsets(n), id(n), body(n);
    std::vector<std::uint8_t> types(n, 1); // VTK_VERTEX
    for (std::size_t i = 0; i < n; ++i)
    {
      connectivity[i] = static_cast<std::int64_t>(i);
      offsets[i]      = static_cast<std::int64_t>(i + 1);
      id[i]           = static_cast<std::int64_t>(s.global_id[i]);
      body[i]         = static_cast<std::int64_t>(s.body[i]);
    }

    std::ofstream out = open(path);
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\">\n"
        << "  <UnstructuredGrid>\n"
        << "    <FieldData>\n"
        << "      <DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">"
        << std::setprecision(12) << simulation.time() << "</DataArray>\n"
        << "    </FieldData>\n"
        << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
        << "      <Points>\n";
    data_array(out, "position", flatten(s.position), 3);
    out << "      </Points>\n      <Cells>\n";
    data_array(out, "connectivity", connectivity, 1);
    data_array(out, "offsets", offsets, 1);
    data_array(out, "types", types, 1);
    out << "      </Cells>\n      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    data_array(out, "id", id, 1);
    data_array(out, "body_id", body, 1);
    data_array(out, "radius", s.radius, 1);
    data_array(out, "velocity", flatten(s.velocity), 3);
    data_array(out, "angular_velocity", flatten(s.angular_velocity), 3);
    data_array(out, "force", flatten(s.force), 3);
    out << "      </PointData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  }

  void write_walls_vtu(const std::string &path, const Simulation &simulation)
  {
    const auto               &walls = simulation.walls();
    std::vector<double>       points;
    std::vector<std::int64_t> connectivity, offsets;
    std::vector<std::uint8_t> types;
    std::vector<Vec3>         force, velocity;
    std::vector<double>       pressure;
    std::int64_t              n_points = 0;
    for (const Wall &w : walls)
    {
      for (unsigned int k = 0; k < w.n_vertices(); ++k)
      {
        points.insert(points.end(), {w.vertex(k).x, w.vertex(k).y, w.vertex(k).z});
        connectivity.push_back(n_points++);
      }
      offsets.push_back(n_points);
      types.push_back(w.n_vertices() == 3 ? 5 : 9); // VTK_TRIANGLE, VTK_QUAD
      force.push_back(w.force);
      velocity.push_back(w.velocity);
      pressure.push_back(dot(w.force, w.unit_normal()) / w.area());
    }

    std::ofstream out = open(path);
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\">\n"
        << "  <UnstructuredGrid>\n"
        << "    <Piece NumberOfPoints=\"" << n_points << "\" NumberOfCells=\"" << walls.size() << "\">\n"
        << "      <Points>\n";
    data_array(out, "position", points, 3);
    out << "      </Points>\n      <Cells>\n";
    data_array(out, "connectivity", connectivity, 1);
    data_array(out, "offsets", offsets, 1);
    data_array(out, "types", types, 1);
    out << "      </Cells>\n      <CellData Vectors=\"force\">\n";
    data_array(out, "force", flatten(force), 3);
    data_array(out, "velocity", flatten(velocity), 3);
    data_array(out, "normal_stress", pressure, 1);
    out << "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  }

  void write_bonds_vtu(const std::string &path, const Simulation &simulation)
  {
    const BondSet                &bonds   = simulation.bonds();
    const auto                   &x       = simulation.spheres().position;
    const std::vector<BondReport> reports = bond_reports(simulation);
    const std::size_t             n       = bonds.size();
    std::vector<Vec3>             points(2 * n);
    std::vector<std::uint8_t>     broken(n);
    std::vector<double> normal(n), shear(n), twist(n), bend(n), tensile(n), shear_ratio(n), strain(n);
    for (std::size_t k = 0; k < n; ++k)
    {
      points[2 * k]       = x[bonds.a[k]];
      points[2 * k + 1]   = x[bonds.b[k]];
      broken[k]           = bonds.intact[k] == 0;
      normal[k]           = reports[k].normal_force;
      shear[k]            = reports[k].shear_force;
      twist[k]            = reports[k].twisting_moment;
      bend[k]             = reports[k].bending_moment;
      tensile[k]          = reports[k].tensile_ratio;
      shear_ratio[k]      = reports[k].shear_ratio;
      strain[k]           = reports[k].strain;
    }
    std::ofstream out = begin_lines_vtu(path, points, "normal_force");
    data_array(out, "normal_force", normal, 1);
    data_array(out, "shear_force", shear, 1);
    data_array(out, "twisting_moment", twist, 1);
    data_array(out, "bending_moment", bend, 1);
    data_array(out, "tensile_stress_ratio", tensile, 1);
    data_array(out, "shear_stress_ratio", shear_ratio, 1);
    data_array(out, "strain", strain, 1);
    data_array(out, "broken", broken, 1);
    data_array(out, "group", bonds.group, 1);
    data_array(out, "rib", bonds.rib, 1);
    end_lines_vtu(out);
  }

  void write_contacts_vtu(const std::string &path, const Simulation &simulation)
  {
    const SphereSet          &s = simulation.spheres();
    std::vector<Vec3>         points;
    std::vector<double>       normal, overlap;
    std::vector<Vec3>         force;
    std::vector<std::uint8_t> geogrid;
    for (const ContactRecord &c : simulation.contacts())
      if (!c.is_wall)
      {
        points.push_back(s.position[c.sphere]);
        points.push_back(s.position[c.other]);
        normal.push_back(-dot(c.force_on_a, c.normal));
        force.push_back(c.force_on_a);
        overlap.push_back(c.overlap);
        geogrid.push_back(s.motion[c.sphere] != SphereSet::Motion::clump_member ||
                          s.motion[c.other] != SphereSet::Motion::clump_member);
      }
    std::ofstream out = begin_lines_vtu(path, points, "normal_force");
    data_array(out, "normal_force", normal, 1);
    data_array(out, "force", flatten(force), 3);
    data_array(out, "overlap", overlap, 1);
    data_array(out, "geogrid", geogrid, 1);
    end_lines_vtu(out);
  }

  void write_pvd(const std::string &path, const std::vector<std::pair<double, std::string>> &files)
  {
    std::ofstream out = open(path);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n"
        << std::setprecision(12);
    for (const auto &[t, file] : files)
      out << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << file << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
  }

  VtuSeriesWriter::VtuSeriesWriter(const std::string &directory)
    : directory_(directory)
  {}

  void VtuSeriesWriter::write(const Simulation &simulation)
  {
    char tag[16];
    std::snprintf(tag, sizeof(tag), "%05u", index_++);
    const std::string particles = directory_ + "/particles_" + tag + ".vtu";
    const std::string walls     = directory_ + "/walls_" + tag + ".vtu";
    write_particles_vtu(particles, simulation);
    write_walls_vtu(walls, simulation);
    const double time = time_origin_ + simulation.time();
    particle_files_.emplace_back(time, basename(particles));
    wall_files_.emplace_back(time, basename(walls));
    write_pvd(directory_ + "/particles.pvd", particle_files_);
    write_pvd(directory_ + "/walls.pvd", wall_files_);
    if (simulation.bonds().size() > 0)
    {
      const std::string bonds = directory_ + "/bonds_" + tag + ".vtu";
      write_bonds_vtu(bonds, simulation);
      bond_files_.emplace_back(time, basename(bonds));
      write_pvd(directory_ + "/bonds.pvd", bond_files_);
    }
    if (write_contacts_)
    {
      const std::string contacts = directory_ + "/contacts_" + tag + ".vtu";
      write_contacts_vtu(contacts, simulation);
      contact_files_.emplace_back(time, basename(contacts));
      write_pvd(directory_ + "/contacts.pvd", contact_files_);
    }
  }

  std::vector<std::string> VtuSeriesWriter::series_files() const
  {
    std::vector<std::string> files{directory_ + "/particles.pvd", directory_ + "/walls.pvd"};
    if (!bond_files_.empty())
      files.push_back(directory_ + "/bonds.pvd");
    if (!contact_files_.empty())
      files.push_back(directory_ + "/contacts.pvd");
    return files;
  }

  CsvSeries::CsvSeries(const std::string &path, const std::vector<std::string> &columns)
    : path_(path)
    , n_columns_(columns.size())
    , file_(open(path))
  {
    for (std::size_t k = 0; k < columns.size(); ++k)
      file_ << (k ? "," : "") << columns[k];
    file_ << '\n';
    file_ << std::setprecision(10);
  }

  void CsvSeries::add_row(const std::vector<double> &values)
  {
    Assert(values.size() == n_columns_, dealii::ExcDimensionMismatch(values.size(), n_columns_));
    for (std::size_t k = 0; k < values.size(); ++k)
      file_ << (k ? "," : "") << values[k];
    file_ << std::endl;
  }
} // namespace interlock::dem
