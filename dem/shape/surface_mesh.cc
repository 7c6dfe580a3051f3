#include <dem/shape/surface_mesh.h>

#include <deal.II/base/exceptions.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace interlock::dem
{
  using dealii::ExcMessage;

  namespace
  {
    std::string where(const std::string &name, const unsigned int line)
    {
      return "'" + name + "'" + (line > 0 ? ", line " + std::to_string(line) : std::string());
    }

    std::string format(const double v)
    {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", v);
      return buf;
    }

    /** Merge vertices closer than @p tolerance (m); returns the new index of every old vertex. */
    std::vector<unsigned int> weld(const std::vector<Vec3> &in, const double tolerance,
                                   std::vector<Vec3> &out)
    {
      std::vector<unsigned int> map(in.size());
      out.clear();
      if (tolerance <= 0.)
      {
        std::map<std::array<double, 3>, unsigned int> seen;
        for (std::size_t i = 0; i < in.size(); ++i)
        {
          const auto [it, inserted] =
            seen.emplace(std::array<double, 3>{{in[i].x, in[i].y, in[i].z}}, static_cast<unsigned int>(out.size()));
          if (inserted)
            out.push_back(in[i]);
          map[i] = it->second;
        }
        return map;
      }
      // Hash grid of cell size = tolerance: a vertex within the tolerance of a kept one lies
      // in one of the 27 cells around it. The first vertex met is kept (deterministic).
      Vec3 lo = in.empty() ? Vec3{} : in[0];
      for (const Vec3 &p : in)
        for (int k = 0; k < 3; ++k)
          lo[k] = std::min(lo[k], p[k]);
      struct Key
      {
        std::int64_t i, j, k;
        bool         operator==(const Key &o) const { return i == o.i && j == o.j && k == o.k; }
      };
      struct KeyHash
      {
        std::size_t operator()(const Key &c) const
        {
          return static_cast<std::size_t>(c.i * 73856093LL ^ c.j * 19349663LL ^ c.k * 83492791LL);
        }
      };
      std::unordered_map<Key, std::vector<unsigned int>, KeyHash> grid;
      const double tol2 = tolerance * tolerance;
      for (std::size_t i = 0; i < in.size(); ++i)
      {
        const Key c{static_cast<std::int64_t>(std::floor((in[i].x - lo.x) / tolerance)),
                    static_cast<std::int64_t>(std::floor((in[i].y - lo.y) / tolerance)),
                    static_cast<std::int64_t>(std::floor((in[i].z - lo.z) / tolerance))};
        int found = -1;
        for (int a = -1; a <= 1 && found < 0; ++a)
          for (int b = -1; b <= 1 && found < 0; ++b)
            for (int d = -1; d <= 1 && found < 0; ++d)
            {
              const auto it = grid.find({c.i + a, c.j + b, c.k + d});
              if (it == grid.end())
                continue;
              for (const unsigned int v : it->second)
                if (norm_square(out[v] - in[i]) <= tol2)
                {
                  found = static_cast<int>(v);
                  break;
                }
            }
        if (found < 0)
        {
          found = static_cast<int>(out.size());
          out.push_back(in[i]);
          grid[c].push_back(static_cast<unsigned int>(found));
        }
        map[i] = static_cast<unsigned int>(found);
      }
      return map;
    }

    double bounding_diagonal(const std::vector<Vec3> &v)
    {
      if (v.empty())
        return 0.;
      Vec3 lo = v[0], hi = v[0];
      for (const Vec3 &p : v)
        for (int k = 0; k < 3; ++k)
        {
          lo[k] = std::min(lo[k], p[k]);
          hi[k] = std::max(hi[k], p[k]);
        }
      return norm(hi - lo);
    }

    void check_weld_tolerance(const double tol, const std::string &name)
    {
      AssertThrow(tol >= 0. && tol <= 1e-2,
                  ExcMessage("Surface mesh '" + name + "': weld tolerance " + format(tol) +
                             " is outside [0, 1e-2] (a fraction of the bounding-box diagonal)."));
    }

    /** Parse a whole token as a finite double. */
    bool parse_double(const std::string &token, double &value)
    {
      if (token.empty())
        return false;
      char *end = nullptr;
      value     = std::strtod(token.c_str(), &end);
      return end != token.c_str() && *end == '\0' && std::isfinite(value);
    }

    std::vector<std::string> split_whitespace(const std::string &line)
    {
      std::vector<std::string> tokens;
      std::size_t              i = 0;
      while (i < line.size())
      {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
          ++i;
        const std::size_t start = i;
        while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i])))
          ++i;
        if (i > start)
          tokens.push_back(line.substr(start, i - start));
      }
      return tokens;
    }

    std::string read_whole_file(const std::string &path)
    {
      std::ifstream in(path, std::ios::binary);
      AssertThrow(in, ExcMessage("Cannot open the surface mesh file '" + path +
                                 "': check the path and that the file is readable."));
      std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      AssertThrow(!data.empty(), ExcMessage("Surface mesh file '" + path +
                                            "' is empty: re-export the particle surface."));
      return data;
    }

    std::uint32_t read_u32(const std::string &data, const std::size_t at)
    {
      std::uint32_t v = 0;
      for (int b = 3; b >= 0; --b)
        v = (v << 8) | static_cast<unsigned char>(data[at + b]);
      return v;
    }

    float read_f32(const std::string &data, const std::size_t at)
    {
      const std::uint32_t bits = read_u32(data, at);
      float               f;
      std::memcpy(&f, &bits, sizeof f);
      return f;
    }

    void put_u32(std::string &out, std::uint32_t v)
    {
      for (int b = 0; b < 4; ++b, v >>= 8)
        out.push_back(static_cast<char>(v & 0xffu));
    }

    void put_f32(std::string &out, const double v)
    {
      const float   f = static_cast<float>(v);
      std::uint32_t bits;
      std::memcpy(&bits, &f, sizeof bits);
      put_u32(out, bits);
    }

    bool starts_with_solid(const std::string &data)
    {
      std::size_t i = 0;
      while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i])))
        ++i;
      return data.compare(i, 5, "solid") == 0;
    }

    SurfaceMesh finish_reading(SurfaceMesh mesh, const MeshReadOptions &options)
    {
      if (!options.validate)
        return mesh;
      if (options.flip_inverted)
      {
        const MeshCheck c = mesh.check();
        if (c.signed_volume < 0.)
          mesh.flip_orientation();
      }
      mesh.validate();
      return mesh;
    }

    SurfaceMesh read_stl_binary(const std::string &data, const std::string &path,
                                const MeshReadOptions &options)
    {
      const std::uint32_t n = read_u32(data, 80);
      std::vector<std::array<Vec3, 3>> corners(n);
      for (std::uint32_t t = 0; t < n; ++t)
      {
        const std::size_t at = 84 + 50 * static_cast<std::size_t>(t) + 12; // skip the normal
        for (int k = 0; k < 3; ++k)
        {
          Vec3 &p = corners[t][k];
          for (int d = 0; d < 3; ++d)
            p[d] = read_f32(data, at + 12 * k + 4 * d);
          AssertThrow(is_finite(p),
                      ExcMessage("Binary STL '" + path + "': triangle " + std::to_string(t) +
                                 " has a non-finite coordinate (NaN or infinity). Fix the "
                                 "exporter or remove the triangle."));
        }
      }
      AssertThrow(n > 0, ExcMessage("Binary STL '" + path + "' holds no triangles."));
      return SurfaceMesh::from_triangle_soup(corners, options.weld_tolerance, path);
    }

    SurfaceMesh read_stl_ascii(const std::string &data, const std::string &path,
                               const MeshReadOptions &options)
    {
      std::vector<std::array<Vec3, 3>> corners;
      std::vector<unsigned int>        lines;
      std::istringstream               in(data);
      std::string                      line;
      unsigned int                     line_no = 0, n_in_loop = 0, facet_line = 0;
      bool                             in_solid = false, in_facet = false;
      std::array<Vec3, 3>              tri;
      auto fail = [&](const std::string &what) {
        AssertThrow(false, ExcMessage("ASCII STL " + where(path, line_no) + ": " + what));
      };
      while (std::getline(in, line))
      {
        ++line_no;
        const std::vector<std::string> tok = split_whitespace(line);
        if (tok.empty())
          continue;
        const std::string &key = tok[0];
        if (key == "solid")
        {
          if (in_solid)
            fail("'solid' inside a solid (missing 'endsolid').");
          in_solid = true;
        }
        else if (!in_solid)
          fail("expected 'solid', found '" + key + "'. Is this an STL file?");
        else if (key == "endsolid")
        {
          if (in_facet)
            fail("'endsolid' inside a facet (missing 'endfacet').");
          in_solid = false;
        }
        else if (key == "facet")
        {
          if (in_facet)
            fail("'facet' inside a facet (missing 'endfacet').");
          in_facet   = true;
          n_in_loop  = 0;
          facet_line = line_no;
        }
        else if (key == "outer" || key == "endloop")
        {
          if (!in_facet)
            fail("'" + key + "' outside a facet.");
        }
        else if (key == "vertex")
        {
          if (!in_facet)
            fail("'vertex' outside a facet.");
          if (tok.size() != 4)
            fail("a vertex needs three coordinates, found " + std::to_string(tok.size() - 1) + ".");
          if (n_in_loop >= 3)
            fail("a facet with more than three vertices; STL facets are triangles.");
          for (int d = 0; d < 3; ++d)
            if (!parse_double(tok[1 + d], tri[n_in_loop][d]))
              fail("'" + tok[1 + d] + "' is not a finite number.");
          ++n_in_loop;
        }
        else if (key == "endfacet")
        {
          if (!in_facet)
            fail("'endfacet' outside a facet.");
          if (n_in_loop != 3)
            fail("the facet has " + std::to_string(n_in_loop) + " vertices; STL facets are triangles.");
          corners.push_back(tri);
          lines.push_back(facet_line);
          in_facet = false;
        }
        else
          fail("unknown keyword '" + key + "'.");
      }
      AssertThrow(!in_facet, ExcMessage("ASCII STL '" + path + "' ends inside a facet (line " +
                                        std::to_string(facet_line) + "): the file is truncated."));
      AssertThrow(!corners.empty(), ExcMessage("ASCII STL '" + path + "' holds no facets."));
      return SurfaceMesh::from_triangle_soup(corners, options.weld_tolerance, path, lines);
    }
  } // namespace

  SurfaceMesh::SurfaceMesh(std::vector<Vec3> vertices, std::vector<Triangle> triangles, std::string name,
                           std::vector<unsigned int> triangle_lines)
    : vertices_(std::move(vertices))
    , triangles_(std::move(triangles))
    , name_(std::move(name))
    , triangle_lines_(std::move(triangle_lines))
  {
    AssertThrow(triangle_lines_.empty() || triangle_lines_.size() == triangles_.size(),
                ExcMessage("Surface mesh '" + name_ + "': one source line per triangle expected."));
    for (std::size_t t = 0; t < triangles_.size(); ++t)
      for (const unsigned int v : triangles_[t])
        AssertThrow(v < vertices_.size(),
                    ExcMessage("Surface mesh " + where(name_, source_line(t)) + ": triangle " +
                               std::to_string(t) + " refers to vertex " + std::to_string(v) +
                               " but there are only " + std::to_string(vertices_.size()) + " vertices."));
  }

  SurfaceMesh SurfaceMesh::from_triangle_soup(const std::vector<std::array<Vec3, 3>> &corners,
                                              const double weld_tolerance, std::string name,
                                              std::vector<unsigned int> triangle_lines)
  {
    check_weld_tolerance(weld_tolerance, name);
    std::vector<Vec3> raw;
    raw.reserve(3 * corners.size());
    for (const auto &c : corners)
      raw.insert(raw.end(), c.begin(), c.end());
    std::vector<Vec3>              welded;
    const std::vector<unsigned int> map = weld(raw, weld_tolerance * bounding_diagonal(raw), welded);
    std::vector<Triangle>          triangles(corners.size());
    for (std::size_t t = 0; t < corners.size(); ++t)
      triangles[t] = {{map[3 * t], map[3 * t + 1], map[3 * t + 2]}};
    return SurfaceMesh(std::move(welded), std::move(triangles), std::move(name), std::move(triangle_lines));
  }

  Vec3 SurfaceMesh::area_normal(const unsigned int t) const
  {
    const Vec3 &a = corner(t, 0), &b = corner(t, 1), &c = corner(t, 2);
    return cross(b - a, c - a);
  }

  double SurfaceMesh::surface_area() const
  {
    double a = 0.;
    for (unsigned int t = 0; t < n_triangles(); ++t)
      a += 0.5 * norm(area_normal(t));
    return a;
  }

  double SurfaceMesh::signed_volume() const
  {
    // Tetrahedra from a reference point inside the bounding box (the vertex mean): the sum is
    // independent of the point for a closed mesh, and a nearby point keeps the digits.
    Vec3 o;
    for (const Vec3 &p : vertices_)
      o += p;
    if (!vertices_.empty())
      o *= 1. / vertices_.size();
    double v = 0.;
    for (unsigned int t = 0; t < n_triangles(); ++t)
      v += dot(corner(t, 0) - o, cross(corner(t, 1) - o, corner(t, 2) - o));
    return v / 6.;
  }

  SolidProperties SurfaceMesh::solid_properties() const
  {
    Vec3 o;
    for (const Vec3 &p : vertices_)
      o += p;
    if (!vertices_.empty())
      o *= 1. / vertices_.size();

    // Eberly (2002), after Mirtich (1996): the integrals of 1, x, y, z, x², y², z², xy, yz, zx
    // over the solid as sums over triangles of polynomials in the corner coordinates.
    auto subexpressions = [](const double w0, const double w1, const double w2, double &f1, double &f2,
                             double &f3, double &g0, double &g1, double &g2) {
      const double temp0 = w0 + w1;
      f1                 = temp0 + w2;
      const double temp1 = w0 * w0;
      const double temp2 = temp1 + w1 * temp0;
      f2                 = temp2 + w2 * f1;
      f3                 = w0 * temp1 + w1 * temp2 + w2 * f2;
      g0                 = f2 + w0 * (f1 + w0);
      g1                 = f2 + w1 * (f1 + w1);
      g2                 = f2 + w2 * (f1 + w2);
    };
    double integral[10] = {0., 0., 0., 0., 0., 0., 0., 0., 0., 0.};
    for (unsigned int t = 0; t < n_triangles(); ++t)
    {
      const Vec3   p0 = corner(t, 0) - o, p1 = corner(t, 1) - o, p2 = corner(t, 2) - o;
      const Vec3   d  = cross(p1 - p0, p2 - p0);
      double       f1x, f2x, f3x, g0x, g1x, g2x, f1y, f2y, f3y, g0y, g1y, g2y, f1z, f2z, f3z, g0z, g1z, g2z;
      subexpressions(p0.x, p1.x, p2.x, f1x, f2x, f3x, g0x, g1x, g2x);
      subexpressions(p0.y, p1.y, p2.y, f1y, f2y, f3y, g0y, g1y, g2y);
      subexpressions(p0.z, p1.z, p2.z, f1z, f2z, f3z, g0z, g1z, g2z);
      integral[0] += d.x * f1x;
      integral[1] += d.x * f2x;
      integral[2] += d.y * f2y;
      integral[3] += d.z * f2z;
      integral[4] += d.x * f3x;
      integral[5] += d.y * f3y;
      integral[6] += d.z * f3z;
      integral[7] += d.x * (p0.y * g0x + p1.y * g1x + p2.y * g2x);
      integral[8] += d.y * (p0.z * g0y + p1.z * g1y + p2.z * g2y);
      integral[9] += d.z * (p0.x * g0z + p1.x * g1z + p2.x * g2z);
    }
    const double mult[10] = {1. / 6, 1. / 24, 1. / 24, 1. / 24, 1. / 60, 1. / 60, 1. / 60, 1. / 120, 1. / 120, 1. / 120};
    for (int k = 0; k < 10; ++k)
      integral[k] *= mult[k];

    SolidProperties s;
    s.volume = integral[0];
    AssertThrow(s.volume > 0., ExcMessage("Surface mesh '" + name_ + "' encloses no positive volume (" +
                                          format(s.volume) + " m³): validate() it first."));
    const Vec3 c{integral[1] / s.volume, integral[2] / s.volume, integral[3] / s.volume};
    s.centroid = c + o;
    auto &I    = s.inertia;
    I[0][0]    = integral[5] + integral[6] - s.volume * (c.y * c.y + c.z * c.z);
    I[1][1]    = integral[4] + integral[6] - s.volume * (c.z * c.z + c.x * c.x);
    I[2][2]    = integral[4] + integral[5] - s.volume * (c.x * c.x + c.y * c.y);
    I[0][1] = I[1][0] = -(integral[7] - s.volume * c.x * c.y);
    I[1][2] = I[2][1] = -(integral[8] - s.volume * c.y * c.z);
    I[0][2] = I[2][0] = -(integral[9] - s.volume * c.z * c.x);
    return s;
  }

  double SurfaceMesh::equivalent_diameter() const
  {
    return std::cbrt(6. * std::abs(signed_volume()) / M_PI);
  }

  std::array<Vec3, 2> SurfaceMesh::bounding_box() const
  {
    if (vertices_.empty())
      return {{Vec3{}, Vec3{}}};
    Vec3 lo = vertices_[0], hi = vertices_[0];
    for (const Vec3 &p : vertices_)
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
    return {{lo, hi}};
  }

  unsigned int SurfaceMesh::source_line(const unsigned int t) const
  {
    return t < triangle_lines_.size() ? triangle_lines_[t] : 0;
  }

  MeshCheck SurfaceMesh::check() const
  {
    MeshCheck c;
    for (const Vec3 &p : vertices_)
      if (!is_finite(p))
        ++c.n_nonfinite_vertices;
    if (c.n_nonfinite_vertices > 0)
      return c;

    const double diag = bounding_diagonal(vertices_);
    const double area_floor = 1e-12 * diag * diag; // |(b − a) × (c − a)| below this: zero area
    for (unsigned int t = 0; t < n_triangles(); ++t)
    {
      const Triangle &tr = triangles_[t];
      if (tr[0] == tr[1] || tr[1] == tr[2] || tr[2] == tr[0] || norm(area_normal(t)) <= area_floor)
      {
        if (c.n_degenerate_triangles++ == 0)
          c.first_degenerate = static_cast<int>(t);
      }
    }

    // Edges as (min, max, triangle, forward) sorted: each group is the set of triangles
    // using one undirected edge.
    struct EdgeUse
    {
      std::uint64_t key;
      unsigned int  triangle;
      bool          forward;
    };
    std::vector<EdgeUse> uses;
    uses.reserve(3 * triangles_.size());
    for (unsigned int t = 0; t < n_triangles(); ++t)
      for (int k = 0; k < 3; ++k)
      {
        const unsigned int a = triangles_[t][k], b = triangles_[t][(k + 1) % 3];
        if (a == b)
          continue;
        const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
        uses.push_back({(lo << 32) | hi, t, a < b});
      }
    std::sort(uses.begin(), uses.end(), [](const EdgeUse &x, const EdgeUse &y) {
      return x.key < y.key || (x.key == y.key && x.triangle < y.triangle);
    });

    std::vector<unsigned int> parent(triangles_.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](unsigned int x) {
      while (parent[x] != x)
        x = parent[x] = parent[parent[x]];
      return x;
    };
    const std::size_t n_uses = uses.size();
    for (std::size_t i = 0; i < n_uses;)
    {
      std::size_t j = i + 1;
      while (j < n_uses && uses[j].key == uses[i].key)
        ++j;
      const std::size_t n = j - i;
      if (n == 1)
      {
        if (c.n_boundary_edges++ == 0)
          c.first_boundary = static_cast<int>(uses[i].triangle);
      }
      else if (n > 2)
      {
        if (c.n_nonmanifold_edges++ == 0)
          c.first_nonmanifold = static_cast<int>(uses[i].triangle);
      }
      else if (uses[i].forward == uses[i + 1].forward)
      {
        if (c.n_inconsistent_edges++ == 0)
          c.first_inconsistent = static_cast<int>(uses[i + 1].triangle);
      }
      const unsigned int root = find(uses[i].triangle);
      for (std::size_t k = i + 1; k < j; ++k)
        parent[find(uses[k].triangle)] = root;
      i = j;
    }
    for (unsigned int t = 0; t < n_triangles(); ++t)
      if (find(t) == t)
        ++c.n_shells;
    c.signed_volume = signed_volume();
    return c;
  }

  void SurfaceMesh::validate() const
  {
    const MeshCheck c    = check();
    auto            at   = [&](const int t) {
      const unsigned int line = source_line(static_cast<unsigned int>(t));
      return "triangle " + std::to_string(t) + (line > 0 ? " (line " + std::to_string(line) + ")" : "");
    };
    const std::string mesh = "Surface mesh '" + name_ + "'";
    AssertThrow(c.n_nonfinite_vertices == 0,
                ExcMessage(mesh + ": " + std::to_string(c.n_nonfinite_vertices) +
                           " vertices have non-finite coordinates (NaN or infinity). Fix the exporter."));
    AssertThrow(n_triangles() >= 4,
                ExcMessage(mesh + " has " + std::to_string(n_triangles()) +
                           " triangles; a closed surface needs at least 4. Check that the file "
                           "holds the whole particle."));
    AssertThrow(c.n_degenerate_triangles == 0,
                ExcMessage(mesh + ": " + std::to_string(c.n_degenerate_triangles) +
                           " degenerate (zero-area) triangles, the first is " + at(c.first_degenerate) +
                           ". Remove them (MeshLab: Cleaning and Repairing > Remove Zero Area Faces); "
                           "if the file has none, the weld tolerance merged distinct vertices: lower "
                           "MeshReadOptions::weld_tolerance."));
    AssertThrow(c.n_nonmanifold_edges == 0,
                ExcMessage(mesh + ": " + std::to_string(c.n_nonmanifold_edges) +
                           " non-manifold edges (shared by more than two triangles), the first at " +
                           at(c.first_nonmanifold) +
                           ". The surface touches itself or holds internal or duplicated faces; "
                           "repair it (MeshLab: Repair Non Manifold Edges, Remove Duplicate Faces)."));
    AssertThrow(c.n_boundary_edges == 0,
                ExcMessage(mesh + " is open: " + std::to_string(c.n_boundary_edges) +
                           " boundary edges (used by one triangle only), the first at " +
                           at(c.first_boundary) +
                           ". A particle surface must be closed (watertight): fill the holes "
                           "(MeshLab: Close Holes) or re-export the scan as a closed solid."));
    AssertThrow(c.n_inconsistent_edges == 0,
                ExcMessage(mesh + " has inconsistent orientation: " + std::to_string(c.n_inconsistent_edges) +
                           " edges are traversed in the same direction by both their triangles, "
                           "the first at " + at(c.first_inconsistent) +
                           ". Re-orient the faces coherently (MeshLab: Re-Orient all Faces Coherently)."));
    AssertThrow(c.n_shells == 1,
                ExcMessage(mesh + " holds " + std::to_string(c.n_shells) +
                           " separate closed surfaces; a particle template must be one solid. "
                           "Write one particle per file or remove the stray pieces."));
    AssertThrow(c.signed_volume > 0.,
                ExcMessage(mesh + ": normals point inward (the enclosed volume " + format(c.signed_volume) +
                           " m³ is negative); flip the triangle order (swap two vertices of every "
                           "triangle), or read with MeshReadOptions::flip_inverted = true."));
  }

  void SurfaceMesh::flip_orientation()
  {
    for (Triangle &t : triangles_)
      std::swap(t[1], t[2]);
  }

  void SurfaceMesh::transform(const std::array<std::array<double, 3>, 3> &r, const Vec3 &translation)
  {
    for (Vec3 &p : vertices_)
    {
      const Vec3 q = p;
      for (int i = 0; i < 3; ++i)
        p[i] = r[i][0] * q.x + r[i][1] * q.y + r[i][2] * q.z + translation[i];
    }
  }

  void SurfaceMesh::scale(const double factor)
  {
    AssertThrow(factor > 0. && std::isfinite(factor),
                ExcMessage("Surface mesh '" + name_ + "': scale factor " + format(factor) + " is not > 0."));
    for (Vec3 &p : vertices_)
      p *= factor;
  }

  SurfaceMesh read_stl(const std::string &path, const MeshReadOptions &options)
  {
    const std::string data = read_whole_file(path);
    check_weld_tolerance(options.weld_tolerance, path);
    if (data.size() >= 84)
    {
      const std::uint64_t n = read_u32(data, 80);
      if (data.size() == 84 + 50 * n)
        return finish_reading(read_stl_binary(data, path, options), options);
    }
    if (starts_with_solid(data))
      return finish_reading(read_stl_ascii(data, path, options), options);
    AssertThrow(data.size() >= 84,
                ExcMessage("STL file '" + path + "' has " + std::to_string(data.size()) +
                           " bytes and does not begin with 'solid': too short for a binary STL "
                           "(84-byte header) and not ASCII STL. The file is truncated or not an STL."));
    const std::uint64_t n = read_u32(data, 80);
    AssertThrow(false, ExcMessage("Binary STL '" + path + "' announces " + std::to_string(n) +
                                  " triangles (84 + 50 n = " + std::to_string(84 + 50 * n) +
                                  " bytes) but the file has " + std::to_string(data.size()) +
                                  " bytes: it is truncated or not an STL file. Re-export it."));
    return {};
  }

  SurfaceMesh read_obj(const std::string &path, const MeshReadOptions &options)
  {
    const std::string data = read_whole_file(path);
    check_weld_tolerance(options.weld_tolerance, path);
    std::vector<Vec3>                  vertices;
    std::vector<SurfaceMesh::Triangle> triangles;
    std::vector<unsigned int>          lines;
    std::istringstream                 in(data);
    std::string                        line;
    unsigned int                       line_no = 0;
    while (std::getline(in, line))
    {
      ++line_no;
      const std::vector<std::string> tok = split_whitespace(line);
      if (tok.empty() || tok[0][0] == '#')
        continue;
      const std::string here = "OBJ file " + where(path, line_no) + ": ";
      if (tok[0] == "v")
      {
        AssertThrow(tok.size() >= 4, ExcMessage(here + "a vertex needs three coordinates 'v x y z'."));
        Vec3 p;
        for (int d = 0; d < 3; ++d)
          AssertThrow(parse_double(tok[1 + d], p[d]),
                      ExcMessage(here + "'" + tok[1 + d] + "' is not a finite number."));
        vertices.push_back(p);
      }
      else if (tok[0] == "f")
      {
        AssertThrow(tok.size() >= 4, ExcMessage(here + "a face needs at least three vertices."));
        std::vector<unsigned int> face;
        for (std::size_t k = 1; k < tok.size(); ++k)
        {
          const std::string index = tok[k].substr(0, tok[k].find('/'));
          char             *end   = nullptr;
          const long        i     = std::strtol(index.c_str(), &end, 10);
          AssertThrow(!index.empty() && *end == '\0' && i != 0,
                      ExcMessage(here + "'" + tok[k] + "' is not a vertex reference (i, i/t, i//n or i/t/n, "
                                 "i a non-zero integer)."));
          const long n = static_cast<long>(vertices.size());
          const long v = i > 0 ? i - 1 : n + i;
          AssertThrow(v >= 0 && v < n,
                      ExcMessage(here + "vertex reference " + std::to_string(i) + " is out of range: " +
                                 std::to_string(n) + " vertices are defined before this line."));
          face.push_back(static_cast<unsigned int>(v));
        }
        for (std::size_t k = 1; k + 1 < face.size(); ++k)
        {
          triangles.push_back({{face[0], face[k], face[k + 1]}});
          lines.push_back(line_no);
        }
      }
    }
    AssertThrow(!triangles.empty(), ExcMessage("OBJ file '" + path + "' holds no faces ('f' lines)."));
    // Weld duplicated vertices (texture seams) and renumber the faces.
    std::vector<Vec3>               welded;
    const std::vector<unsigned int> map = weld(vertices, options.weld_tolerance * bounding_diagonal(vertices), welded);
    for (auto &t : triangles)
      for (unsigned int &v : t)
        v = map[v];
    return finish_reading(SurfaceMesh(std::move(welded), std::move(triangles), path, std::move(lines)), options);
  }

  SurfaceMesh read_surface_mesh(const std::string &path, const MeshReadOptions &options)
  {
    std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : std::string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".stl")
      return read_stl(path, options);
    if (ext == ".obj")
      return read_obj(path, options);
    AssertThrow(false, ExcMessage("Surface mesh file '" + path +
                                  "': unknown extension; use .stl (ASCII or binary) or .obj."));
    return {};
  }

  void write_stl_ascii(const SurfaceMesh &mesh, const std::string &path)
  {
    std::FILE *f = std::fopen(path.c_str(), "w");
    AssertThrow(f, ExcMessage("Cannot write the STL file '" + path + "': check the folder exists."));
    std::fprintf(f, "solid interlock\n");
    for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
    {
      Vec3         n = mesh.area_normal(t);
      const double l = norm(n);
      if (l > 0.)
        n *= 1. / l;
      std::fprintf(f, "  facet normal %.9g %.9g %.9g\n    outer loop\n", n.x, n.y, n.z);
      for (int k = 0; k < 3; ++k)
      {
        const Vec3 &p = mesh.corner(t, k);
        std::fprintf(f, "      vertex %.17g %.17g %.17g\n", p.x, p.y, p.z);
      }
      std::fprintf(f, "    endloop\n  endfacet\n");
    }
    std::fprintf(f, "endsolid interlock\n");
    const bool ok = std::ferror(f) == 0;
    AssertThrow(std::fclose(f) == 0 && ok, ExcMessage("Writing the STL file '" + path + "' failed."));
  }

  void write_stl_binary(const SurfaceMesh &mesh, const std::string &path)
  {
    std::string out(80, ' ');
    const std::string header = "Interlock binary STL";
    out.replace(0, header.size(), header);
    put_u32(out, mesh.n_triangles());
    for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
    {
      Vec3         n = mesh.area_normal(t);
      const double l = norm(n);
      if (l > 0.)
        n *= 1. / l;
      for (int d = 0; d < 3; ++d)
        put_f32(out, n[d]);
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d)
          put_f32(out, mesh.corner(t, k)[d]);
      out.push_back('\0');
      out.push_back('\0');
    }
    std::ofstream f(path, std::ios::binary);
    AssertThrow(f, ExcMessage("Cannot write the STL file '" + path + "': check the folder exists."));
    f.write(out.data(), static_cast<std::streamsize>(out.size()));
    AssertThrow(f, ExcMessage("Writing the STL file '" + path + "' failed."));
  }

  void write_obj(const SurfaceMesh &mesh, const std::string &path)
  {
    std::FILE *f = std::fopen(path.c_str(), "w");
    AssertThrow(f, ExcMessage("Cannot write the OBJ file '" + path + "': check the folder exists."));
    std::fprintf(f, "# Interlock surface mesh, %u vertices, %u triangles, m\n", mesh.n_vertices(), mesh.n_triangles());
    for (const Vec3 &p : mesh.vertices())
      std::fprintf(f, "v %.17g %.17g %.17g\n", p.x, p.y, p.z);
    for (const auto &t : mesh.triangles())
      std::fprintf(f, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
    const bool ok = std::ferror(f) == 0;
    AssertThrow(std::fclose(f) == 0 && ok, ExcMessage("Writing the OBJ file '" + path + "' failed."));
  }

  SurfaceMesh box_mesh(const Vec3 &lo, const Vec3 &hi)
  {
    AssertThrow(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z,
                ExcMessage("box_mesh: hi must exceed lo in every coordinate."));
    std::vector<Vec3> v;
    for (int k = 0; k < 8; ++k)
      v.push_back({(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z});
    // Two outward triangles per face; vertex k has bits (x, y, z).
    std::vector<SurfaceMesh::Triangle> t = {{{0, 2, 1}}, {{1, 2, 3}}, {{4, 5, 6}}, {{5, 7, 6}}, // z− z+
                                            {{0, 1, 4}}, {{1, 5, 4}}, {{2, 6, 3}}, {{3, 6, 7}}, // y− y+
                                            {{0, 4, 2}}, {{2, 4, 6}}, {{1, 3, 5}}, {{3, 7, 5}}}; // x− x+
    return SurfaceMesh(std::move(v), std::move(t), "box");
  }

  SurfaceMesh icosphere(const double radius, const unsigned int subdivisions, const Vec3 &centre)
  {
    AssertThrow(radius > 0., ExcMessage("icosphere: the radius must be > 0 (m)."));
    AssertThrow(subdivisions <= 7, ExcMessage("icosphere: at most 7 subdivisions (327,680 triangles)."));
    const double      g = (1. + std::sqrt(5.)) / 2.;
    std::vector<Vec3> v = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                           {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    for (Vec3 &p : v)
      p *= 1. / norm(p);
    std::vector<SurfaceMesh::Triangle> t = {{{0, 11, 5}}, {{0, 5, 1}}, {{0, 1, 7}}, {{0, 7, 10}}, {{0, 10, 11}},
                                            {{1, 5, 9}}, {{5, 11, 4}}, {{11, 10, 2}}, {{10, 7, 6}}, {{7, 1, 8}},
                                            {{3, 9, 4}}, {{3, 4, 2}}, {{3, 2, 6}}, {{3, 6, 8}}, {{3, 8, 9}},
                                            {{4, 9, 5}}, {{2, 4, 11}}, {{6, 2, 10}}, {{8, 6, 7}}, {{9, 8, 1}}};
    for (unsigned int s = 0; s < subdivisions; ++s)
    {
      std::map<std::pair<unsigned int, unsigned int>, unsigned int> midpoint;
      auto mid = [&](unsigned int a, unsigned int b) {
        const auto key = std::make_pair(std::min(a, b), std::max(a, b));
        const auto it  = midpoint.find(key);
        if (it != midpoint.end())
          return it->second;
        Vec3 m = 0.5 * (v[a] + v[b]);
        m *= 1. / norm(m);
        v.push_back(m);
        return midpoint[key] = static_cast<unsigned int>(v.size() - 1);
      };
      std::vector<SurfaceMesh::Triangle> finer;
      finer.reserve(4 * t.size());
      for (const auto &tr : t)
      {
        const unsigned int a = mid(tr[0], tr[1]), b = mid(tr[1], tr[2]), c = mid(tr[2], tr[0]);
        finer.push_back({{tr[0], a, c}});
        finer.push_back({{tr[1], b, a}});
        finer.push_back({{tr[2], c, b}});
        finer.push_back({{a, b, c}});
      }
      t.swap(finer);
    }
    for (Vec3 &p : v)
      p = centre + radius * p;
    return SurfaceMesh(std::move(v), std::move(t), "icosphere");
  }

  PrincipalExtents principal_extents(const SurfaceMesh &mesh)
  {
    const SolidProperties s = mesh.solid_properties();
    Eigen::Matrix3d       inertia;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        inertia(i, j) = s.inertia[i][j];
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
    std::array<std::pair<double, Vec3>, 3> axis;
    for (int k = 0; k < 3; ++k)
    {
      const Vec3 e{eig.eigenvectors()(0, k), eig.eigenvectors()(1, k), eig.eigenvectors()(2, k)};
      double     lo = std::numeric_limits<double>::max(), hi = -lo;
      for (const Vec3 &p : mesh.vertices())
      {
        lo = std::min(lo, dot(p, e));
        hi = std::max(hi, dot(p, e));
      }
      axis[k] = {hi - lo, e};
    }
    std::sort(axis.begin(), axis.end(), [](const auto &a, const auto &b) { return a.first > b.first; });
    PrincipalExtents p;
    p.longest      = axis[0].first;
    p.intermediate = axis[1].first;
    p.shortest     = axis[2].first;
    // A deterministic sign: the L and I axes point to positive x and y first components.
    for (int k = 0; k < 2; ++k)
    {
      Vec3 &e = axis[k].second;
      const int big = std::abs(e.x) >= std::abs(e.y) && std::abs(e.x) >= std::abs(e.z) ? 0 : (std::abs(e.y) >= std::abs(e.z) ? 1 : 2);
      if (e[big] < 0.)
        e = -e;
    }
    p.axes = {{axis[0].second, axis[1].second, cross(axis[0].second, axis[1].second)}};
    return p;
  }

  double sphericity(const SurfaceMesh &mesh)
  {
    return std::cbrt(M_PI) * std::pow(6. * mesh.signed_volume(), 2. / 3.) / mesh.surface_area();
  }

  SurfaceMesh to_principal_frame(const SurfaceMesh &mesh, const double equivalent_diameter)
  {
    const SolidProperties  s = mesh.solid_properties();
    const PrincipalExtents p = principal_extents(mesh);
    std::array<std::array<double, 3>, 3> r{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        r[i][j] = p.axes[i][j];
    Vec3 t;
    for (int i = 0; i < 3; ++i)
      t[i] = -dot(p.axes[i], s.centroid);
    SurfaceMesh out = mesh;
    out.transform(r, t);
    if (equivalent_diameter > 0.)
      out.scale(equivalent_diameter / std::cbrt(6. * s.volume / M_PI));
    return out;
  }
} // namespace interlock::dem
