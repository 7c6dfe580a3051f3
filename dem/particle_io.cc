#include <dem/particle_io.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <random>
#include <sstream>
#include <unordered_map>

namespace interlock::dem
{
  using dealii::ExcMessage;

  void write_spheres_csv(const std::string &path, const std::vector<SphereSeed> &spheres,
                         const std::string &comment)
  {
    std::ofstream out(path);
    out << "# " << comment << "\nx,y,z,radius,vx,vy,vz\n" << std::setprecision(17);
    for (const SphereSeed &s : spheres)
      out << s.position.x << ',' << s.position.y << ',' << s.position.z << ',' << s.radius << ','
          << s.velocity.x << ',' << s.velocity.y << ',' << s.velocity.z << '\n';
    AssertThrow(out, ExcMessage("Cannot write the sphere file '" + path + "'."));
  }

  std::vector<SphereSeed> read_spheres_csv(const std::string &path)
  {
    std::ifstream in(path);
    AssertThrow(in, ExcMessage("Cannot open the sphere file '" + path +
                               "': check the path; relative paths are taken "
                               "from the .prm file's folder."));
    std::string line;
    unsigned    line_no = 0;
    std::vector<std::string> header;
    while (std::getline(in, line))
    {
      ++line_no;
      if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#')
        continue;
      header = dealii::Utilities::split_string_list(line, ',');
      break;
    }
    std::map<std::string, int> column;
    for (std::size_t k = 0; k < header.size(); ++k)
      column[header[k]] = static_cast<int>(k);
    for (const char *name : {"x", "y", "z", "radius"})
      AssertThrow(column.count(name),
                  ExcMessage("Sphere file '" + path + "', line " + std::to_string(line_no) +
                             ": the header has no column '" + name +
                             "'. It must name x,y,z,radius (m) and optionally vx,vy,vz (m/s)."));
    const bool has_velocity = column.count("vx") && column.count("vy") && column.count("vz");

    std::vector<SphereSeed> spheres;
    while (std::getline(in, line))
    {
      ++line_no;
      if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#')
        continue;
      const std::vector<std::string> fields = dealii::Utilities::split_string_list(line, ',');
      auto value = [&](const std::string &name) {
        const int k = column[name];
        AssertThrow(k < static_cast<int>(fields.size()),
                    ExcMessage("Sphere file '" + path + "', line " + std::to_string(line_no) +
                               ": missing value for column '" + name + "'."));
        char        *end = nullptr;
        const double v   = std::strtod(fields[k].c_str(), &end);
        AssertThrow(end != fields[k].c_str() && *end == '\0' && std::isfinite(v),
                    ExcMessage("Sphere file '" + path + "', line " + std::to_string(line_no) +
                               ": '" + fields[k] + "' in column '" + name + "' is not a number."));
        return v;
      };
      SphereSeed s;
      s.position = {value("x"), value("y"), value("z")};
      s.radius   = value("radius");
      AssertThrow(s.radius > 0.,
                  ExcMessage("Sphere file '" + path + "', line " + std::to_string(line_no) +
                             ": radius " + fields[column["radius"]] + " is not > 0 (m)."));
      if (has_velocity)
        s.velocity = {value("vx"), value("vy"), value("vz")};
      spheres.push_back(s);
    }
    AssertThrow(!spheres.empty(), ExcMessage("Sphere file '" + path + "' holds no spheres."));
    return spheres;
  }

  std::vector<SphereSeed> lattice_spheres(const Box &region, const double radius, const double spacing)
  {
    std::vector<SphereSeed> out;
    int                     n[3];
    for (int k = 0; k < 3; ++k)
      n[k] = static_cast<int>(std::floor((region.hi[k] - region.lo[k] - 2. * radius) / spacing + 1e-9)) + 1;
    AssertThrow(n[0] > 0 && n[1] > 0 && n[2] > 0,
                ExcMessage("Particles/Region is smaller than one sphere of Particles/Radius."));
    for (int iz = 0; iz < n[2]; ++iz)
      for (int iy = 0; iy < n[1]; ++iy)
        for (int ix = 0; ix < n[0]; ++ix)
        {
          SphereSeed s;
          s.position = {region.lo.x + radius + ix * spacing, region.lo.y + radius + iy * spacing,
                        region.lo.z + radius + iz * spacing};
          s.radius   = radius;
          out.push_back(s);
        }
    return out;
  }

  std::vector<SphereSeed> random_spheres(const Box &region, const unsigned int count,
                                         const double r_min, const double r_max,
                                         const unsigned int seed)
  {
    std::mt19937_64                        rng(seed);
    std::uniform_real_distribution<double> unit(0., 1.);
    // Place the largest first (they are the hardest to fit); a hash grid of cell 2 r_max makes
    // each overlap check local.
    std::vector<double> radii(count);
    for (double &r : radii)
      r = r_min + (r_max - r_min) * unit(rng);
    std::sort(radii.begin(), radii.end(), std::greater<>());

    const double                                       h = 2. * r_max;
    std::unordered_map<long, std::vector<std::uint32_t>> grid;
    auto key = [&](const long i, const long j, const long k) { return (i * 73856093L) ^ (j * 19349663L) ^ (k * 83492791L); };
    std::vector<SphereSeed> out;
    out.reserve(count);
    for (const double r : radii)
    {
      bool placed = false;
      for (int attempt = 0; attempt < 2000 && !placed; ++attempt)
      {
        Vec3 x;
        for (int k = 0; k < 3; ++k)
        {
          const double room = region.hi[k] - region.lo[k] - 2. * r;
          AssertThrow(room >= 0., ExcMessage("Particles/Region is thinner than a sphere of Radius max."));
          x[k] = region.lo[k] + r + room * unit(rng);
        }
        const long c[3] = {static_cast<long>(std::floor(x.x / h)), static_cast<long>(std::floor(x.y / h)),
                           static_cast<long>(std::floor(x.z / h))};
        bool free = true;
        for (long a = -1; a <= 1 && free; ++a)
          for (long b = -1; b <= 1 && free; ++b)
            for (long d = -1; d <= 1 && free; ++d)
            {
              const auto it = grid.find(key(c[0] + a, c[1] + b, c[2] + d));
              if (it == grid.end())
                continue;
              for (const std::uint32_t o : it->second)
              {
                const double cut = r + out[o].radius;
                if (norm_square(out[o].position - x) < cut * cut)
                {
                  free = false;
                  break;
                }
              }
            }
        if (!free)
          continue;
        grid[key(c[0], c[1], c[2])].push_back(static_cast<std::uint32_t>(out.size()));
        out.push_back({x, r, {}});
        placed = true;
      }
      AssertThrow(placed, ExcMessage("Particles/Count = " + std::to_string(count) +
                                     " spheres do not fit loosely in Particles/Region: placed " +
                                     std::to_string(out.size()) +
                                     ". Enlarge the region (random placement fills at most ~30 % "
                                     "of its volume) or lower Count."));
    }
    return out;
  }
} // namespace interlock::dem
