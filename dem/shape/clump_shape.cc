#include <dem/shape/clump_shape.h>
#include <dem/shape/text_fields.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

namespace interlock::dem
{
  using dealii::ExcMessage;

  namespace
  {
    using text_fields::parse_double;
    using text_fields::trim;
  } // namespace

  ClumpShape scaled_to_size(const ClumpShape &shape, const double equivalent_diameter)
  {
    AssertThrow(shape.equivalent_diameter > 0.,
                ExcMessage("Clump shape '" + shape.name + "' has no size (equivalent diameter 0): cannot scale it."));
    AssertThrow(equivalent_diameter > 0. && std::isfinite(equivalent_diameter),
                ExcMessage("Clump shape '" + shape.name + "': the target equivalent diameter must be > 0 (m)."));
    const double s   = equivalent_diameter / shape.equivalent_diameter;
    ClumpShape   out = shape;
    for (Vec3 &c : out.centres)
      c *= s;
    for (double &r : out.radii)
      r *= s;
    out.equivalent_diameter = equivalent_diameter;
    ShapeFidelity &f        = out.fidelity;
    f.mesh_volume *= s * s * s;
    f.union_volume *= s * s * s;
    f.union_volume_uncertainty *= s * s * s;
    f.equivalent_diameter *= s;
    f.mean_surface_deviation *= s;
    f.max_surface_deviation *= s;
    return out;
  }

  void write_clump_shape(const ClumpShape &shape, const std::string &path)
  {
    std::FILE *f = std::fopen(path.c_str(), "w");
    AssertThrow(f, ExcMessage("Cannot write the clump shape file '" + path + "': check the folder exists."));
    const ShapeFidelity &q = shape.fidelity;
    std::fprintf(f, "# Interlock clump shape: member spheres x, y, z, radius (m) in the frame of the source surface\n");
    std::fprintf(f, "# name = %s\n", shape.name.c_str());
    std::fprintf(f, "# equivalent_diameter_m = %.17g\n", shape.equivalent_diameter);
    std::fprintf(f, "# n_spheres = %u\n", shape.n_spheres());
    std::fprintf(f, "# mesh_volume_m3 = %.10g\n", q.mesh_volume);
    std::fprintf(f, "# union_volume_m3 = %.10g\n", q.union_volume);
    std::fprintf(f, "# union_volume_uncertainty_m3 = %.3g\n", q.union_volume_uncertainty);
    std::fprintf(f, "# volume_error = %.6f\n", q.volume_error());
    std::fprintf(f, "# mean_surface_deviation_m = %.6g\n", q.mean_surface_deviation);
    std::fprintf(f, "# max_surface_deviation_m = %.6g\n", q.max_surface_deviation);
    std::fprintf(f, "# n_surface_samples = %u\n", q.n_surface_samples);
    for (const std::string &line : shape.provenance)
      std::fprintf(f, "# source: %s\n", line.c_str());
    std::fprintf(f, "x_m,y_m,z_m,radius_m\n");
    for (unsigned int s = 0; s < shape.n_spheres(); ++s)
      std::fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", shape.centres[s].x, shape.centres[s].y, shape.centres[s].z,
                   shape.radii[s]);
    const bool ok = std::ferror(f) == 0;
    AssertThrow(std::fclose(f) == 0 && ok, ExcMessage("Writing the clump shape file '" + path + "' failed."));
  }

  ClumpShape read_clump_shape(const std::string &path)
  {
    std::ifstream in(path);
    AssertThrow(in, ExcMessage("Cannot open the clump shape file '" + path +
                               "': check the path (templates ship in data/templates/)."));
    ClumpShape                          shape;
    std::map<std::string, std::string>  keys;
    std::map<std::string, unsigned int> key_line;
    std::string                         line;
    unsigned int                        line_no = 0, header_line = 0;
    auto here = [&]() { return "Clump shape file '" + path + "', line " + std::to_string(line_no) + ": "; };
    while (std::getline(in, line))
    {
      ++line_no;
      const std::string t = trim(line);
      if (t.empty())
        continue;
      if (t[0] == '#')
      {
        const std::string body = trim(t.substr(1));
        if (body.rfind("source:", 0) == 0)
          shape.provenance.push_back(trim(body.substr(7)));
        else if (const std::size_t eq = body.find('='); eq != std::string::npos)
        {
          const std::string key = trim(body.substr(0, eq));
          keys[key]             = trim(body.substr(eq + 1));
          key_line[key]         = line_no;
        }
        continue;
      }
      if (header_line == 0)
      {
        std::string compact;
        for (const char c : t)
          if (c != ' ' && c != '\t')
            compact += c;
        AssertThrow(compact == "x_m,y_m,z_m,radius_m",
                    ExcMessage(here() + "expected the header 'x_m,y_m,z_m,radius_m', found '" + t + "'."));
        header_line = line_no;
        continue;
      }
      const std::vector<std::string> fields = dealii::Utilities::split_string_list(t, ',');
      AssertThrow(fields.size() == 4,
                  ExcMessage(here() + "expected 4 values x_m,y_m,z_m,radius_m, found " +
                             std::to_string(fields.size()) + "."));
      double v[4];
      for (int k = 0; k < 4; ++k)
        AssertThrow(parse_double(fields[k], v[k]),
                    ExcMessage(here() + "'" + fields[k] + "' is not a finite number."));
      AssertThrow(v[3] > 0., ExcMessage(here() + "radius " + fields[3] + " is not > 0 (m)."));
      shape.centres.push_back({v[0], v[1], v[2]});
      shape.radii.push_back(v[3]);
    }
    AssertThrow(header_line > 0, ExcMessage("Clump shape file '" + path +
                                            "' has no header line 'x_m,y_m,z_m,radius_m' (is it empty?)."));
    AssertThrow(!shape.radii.empty(), ExcMessage("Clump shape file '" + path + "' holds no spheres."));

    auto number = [&](const std::string &key, double &value) {
      const auto it = keys.find(key);
      if (it == keys.end())
        return false;
      line_no = key_line[key];
      AssertThrow(parse_double(it->second, value),
                  ExcMessage(here() + "'" + key + " = " + it->second + "': the value is not a finite number."));
      return true;
    };
    AssertThrow(number("equivalent_diameter_m", shape.equivalent_diameter),
                ExcMessage("Clump shape file '" + path +
                           "' lacks the line '# equivalent_diameter_m = <value>' before the header: the size "
                           "of the source surface (m) that the spheres were made for."));
    AssertThrow(shape.equivalent_diameter > 0.,
                ExcMessage(here() + "equivalent_diameter_m must be > 0 (m)."));
    if (const auto it = keys.find("name"); it != keys.end())
      shape.name = it->second;
    else
      shape.name = path;
    double n = 0.;
    if (number("n_spheres", n))
      AssertThrow(n == static_cast<double>(shape.n_spheres()),
                  ExcMessage(here() + "n_spheres = " + keys["n_spheres"] + " but the file holds " +
                             std::to_string(shape.n_spheres()) + " sphere rows: it is truncated or edited."));
    ShapeFidelity &f = shape.fidelity;
    number("mesh_volume_m3", f.mesh_volume);
    number("union_volume_m3", f.union_volume);
    number("union_volume_uncertainty_m3", f.union_volume_uncertainty);
    number("mean_surface_deviation_m", f.mean_surface_deviation);
    number("max_surface_deviation_m", f.max_surface_deviation);
    double samples = 0.;
    if (number("n_surface_samples", samples))
      f.n_surface_samples = static_cast<unsigned int>(samples);
    f.equivalent_diameter = shape.equivalent_diameter;
    return shape;
  }
} // namespace interlock::dem
