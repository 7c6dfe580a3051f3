#include <dem/geogrid.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace interlock::dem
{
  using dealii::ExcMessage;

  namespace
  {
    /** A length in m written in mm with 4 significant digits, as the `.prm` file gives it. */
    std::string mm(const double length)
    {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.4g", 1e3 * length);
      return buffer;
    }

    std::string of_grid(const GeogridGeometry &g)
    {
      return g.name.empty() ? std::string() : " (geogrid '" + g.name + "')";
    }

    void check_positive(const GeogridGeometry &g, const double value, const char *entry, const char *when = "")
    {
      AssertThrow(std::isfinite(value) && value > 0.,
                  ExcMessage(std::string("Geogrid/") + entry + " must be > 0 mm" + when + ", got " + mm(value) +
                             " mm" + of_grid(g) + "."));
    }

    void check_not_negative(const GeogridGeometry &g, const double value, const char *entry)
    {
      AssertThrow(std::isfinite(value) && value >= 0.,
                  ExcMessage(std::string("Geogrid/") + entry + " must be >= 0 mm (0 selects the default), got " +
                             mm(value) + " mm" + of_grid(g) + "."));
    }

    /** More rib spheres than this on one rib is taken for a unit error (mm given as m). */
    constexpr unsigned int max_rib_spheres = 1000;

    /** The node lattice in the sheet's own frame (MD along x): basis vectors, and the
     * neighbour steps (in lattice indices) that carry a rib. */
    struct Lattice
    {
      Vec3 a1, a2;
      int  n_directions;
      int  step[3][2];
      /** Candidate positions of the rectangle's centre, in lattice indices; all are centres
       * of the half-turn symmetry of the lattice (nodes, rib midpoints, biaxial aperture
       * centres), so a centred rectangle clips a point-symmetric node set out of each. */
      double candidate[4][2];
    };

    Lattice lattice_of(const GeogridGeometry &g)
    {
      Lattice l{};
      if (g.type == GeogridGeometry::Type::biaxial)
      {
        l.a1           = {g.pitch_md(), 0., 0.};
        l.a2           = {0., g.pitch_xmd(), 0.};
        l.n_directions = 2;
        const int    steps[2][2]      = {{1, 0}, {0, 1}};
        const double candidates[4][2] = {{0., 0.}, {0.5, 0.}, {0., 0.5}, {0.5, 0.5}};
        std::copy(&steps[0][0], &steps[0][0] + 4, &l.step[0][0]);
        std::copy(&candidates[0][0], &candidates[0][0] + 8, &l.candidate[0][0]);
      }
      else
      {
        // a2 at 60°; the third rib family, at 120°, is a2 − a1.
        l.a1           = {g.pitch, 0., 0.};
        l.a2           = {0.5 * g.pitch, 0.5 * std::sqrt(3.) * g.pitch, 0.};
        l.n_directions = 3;
        const int    steps[3][2]      = {{1, 0}, {0, 1}, {-1, 1}};
        const double candidates[4][2] = {{0., 0.}, {0.5, 0.}, {0., 0.5}, {-0.5, 0.5}};
        std::copy(&steps[0][0], &steps[0][0] + 6, &l.step[0][0]);
        std::copy(&candidates[0][0], &candidates[0][0] + 8, &l.candidate[0][0]);
      }
      return l;
    }

    double nominal_rib_length(const Lattice &l, const int direction)
    {
      return norm(l.step[direction][0] * l.a1 + l.step[direction][1] * l.a2);
    }
  } // namespace


  double GeogridGeometry::pitch_md() const
  {
    return type == Type::biaxial ? aperture_md + rib_width : pitch;
  }

  double GeogridGeometry::pitch_xmd() const
  {
    return type == Type::biaxial ? aperture_xmd + rib_width : 0.5 * std::sqrt(3.) * pitch;
  }

  double GeogridGeometry::junction_sphere_diameter() const { return junction_thickness; }

  double GeogridGeometry::rib_sphere_diameter_used() const
  {
    // Same cross-section area as the w × t rib: π d² / 4 = w t.
    return rib_sphere_diameter > 0. ? rib_sphere_diameter : std::sqrt(4. * rib_width * rib_thickness / M_PI);
  }

  double GeogridGeometry::rib_sphere_spacing_target() const
  {
    return rib_sphere_spacing > 0. ? rib_sphere_spacing : rib_sphere_diameter_used();
  }

  unsigned int GeogridGeometry::n_rib_spheres(const double rib_length) const
  {
    const double clear = rib_length - junction_sphere_diameter();
    const double n     = std::round(clear / rib_sphere_spacing_target());
    return n < 1. ? 1u : static_cast<unsigned int>(std::min(n, 1e9));
  }

  double GeogridGeometry::rib_sphere_spacing_on(const double rib_length) const
  {
    return (rib_length - junction_sphere_diameter()) / n_rib_spheres(rib_length);
  }

  void GeogridGeometry::validate() const
  {
    if (type == Type::biaxial)
    {
      check_positive(*this, aperture_md, "Aperture MD", " for Type = biaxial");
      check_positive(*this, aperture_xmd, "Aperture XMD", " for Type = biaxial");
    }
    else
      check_positive(*this, pitch, "Pitch", " for Type = triaxial");
    check_positive(*this, rib_width, "Rib width");
    check_positive(*this, rib_thickness, "Rib thickness");
    check_positive(*this, junction_size, "Junction size");
    check_positive(*this, junction_thickness, "Junction thickness");
    check_not_negative(*this, rib_sphere_diameter, "Rib sphere diameter");
    check_not_negative(*this, rib_sphere_spacing, "Rib sphere spacing");

    const double node_spacing = type == Type::biaxial ? std::min(pitch_md(), pitch_xmd()) : pitch;
    const std::string spacing_source =
      type == Type::biaxial ? "aperture + rib width" : std::string("Geogrid/Pitch");
    if (type == Type::triaxial)
      AssertThrow(rib_width < pitch_xmd(),
                  ExcMessage("Geogrid/Rib width (" + mm(rib_width) + " mm) must be smaller than the triangle height " +
                             "Pitch · √3/2 = " + mm(pitch_xmd()) + " mm, or the triangular apertures close" +
                             of_grid(*this) + "."));
    AssertThrow(junction_sphere_diameter() < node_spacing,
                ExcMessage("Geogrid/Junction thickness (" + mm(junction_thickness) +
                           " mm, the junction sphere diameter) must be smaller than the node spacing " +
                           mm(node_spacing) + " mm (" + spacing_source +
                           "), or neighbouring junction spheres overlap and leave no room for rib spheres" +
                           of_grid(*this) + "."));
    AssertThrow(junction_size < node_spacing,
                ExcMessage("Geogrid/Junction size (" + mm(junction_size) + " mm) must be smaller than the node spacing " +
                           mm(node_spacing) + " mm (" + spacing_source + ")" + of_grid(*this) + "."));

    const double longest_rib = type == Type::biaxial ? std::max(pitch_md(), pitch_xmd()) : pitch;
    const double n = std::round((longest_rib - junction_sphere_diameter()) / rib_sphere_spacing_target());
    AssertThrow(n <= max_rib_spheres,
                ExcMessage("Geogrid/Rib sphere spacing (" + mm(rib_sphere_spacing_target()) +
                           " mm; 0 means Geogrid/Rib sphere diameter, or the area-equivalent diameter of the rib) "
                           "puts " + std::to_string(static_cast<long long>(n)) + " spheres on a " + mm(longest_rib) +
                           " mm rib, more than " + std::to_string(max_rib_spheres) +
                           ": check the units (mm) of the rib and sphere entries" + of_grid(*this) + "."));
  }


  GeogridGeometry geogrid_preset(const std::string &name)
  {
    GeogridGeometry g;
    g.name = name;
    const std::string common =
      "The seed study (GSP 331; Biabani & Indraratna 2015) gives no geogrid dimensions, and which product " + name +
      " is, is not known (shared/reference/literature.md, 'Geogrid products').";
    if (name == "BG1")
    {
      g.type               = GeogridGeometry::Type::biaxial;
      g.aperture_md        = 39e-3 - 2.2e-3;
      g.aperture_xmd       = 39e-3 - 2.2e-3;
      g.rib_width          = 2.2e-3;
      g.rib_thickness      = 1.1e-3;
      g.junction_thickness = 4.1e-3;
      g.junction_size      = 4.1e-3;
      g.provenance         = {
        "BG1: Tensar SS20-like biaxial geogrid.",
        common,
        "Pitch 39 x 39 mm: SS20 data sheet; aperture MD = XMD = pitch - rib width = 36.8 mm.",
        "Rib 2.2 mm wide x 1.1 mm thick: SS20 mid-rib, MD values; the TD rib (2.4 x 0.8 mm) is not "
        "used (one rib section for both directions).",
        "Junction thickness 4.1 mm: SS20 node thickness.",
        "Junction size 4.1 mm: assumed equal to the node thickness (not on the data sheet)."};
    }
    else if (name == "BG2")
    {
      g.type          = GeogridGeometry::Type::biaxial;
      g.aperture_md   = 25e-3;
      g.aperture_xmd  = 33e-3;
      g.rib_thickness = 0.76e-3;
      // Not on the data sheet: SS20's MD rib width/depth 2.2/1.1 = 2 and node/rib thickness
      // 4.1/1.1 applied to BX1100's 0.76 mm rib.
      g.rib_width          = 1.52e-3;
      g.junction_thickness = 2.83e-3;
      g.junction_size      = 2.83e-3;
      g.provenance         = {
        "BG2: Tensar BX1100-like biaxial geogrid.",
        common,
        "Aperture 25 mm MD x 33 mm XMD: BX1100 data sheet.",
        "Rib thickness 0.76 mm: BX1100 minimum rib thickness.",
        "Rib width 1.52 mm: assumed, 2 x thickness (SS20's MD mid-rib width/depth 2.2/1.1); not on the "
        "data sheet.",
        "Junction thickness 2.83 mm: assumed, 0.76 x 4.1/1.1 (SS20's node/rib thickness ratio); not on the "
        "data sheet.",
        "Junction size 2.83 mm: assumed equal to the junction thickness; not on the data sheet."};
    }
    else if (name == "TG1")
    {
      g.type               = GeogridGeometry::Type::triaxial;
      g.pitch              = 40e-3;
      g.rib_width          = 1.1e-3;
      g.rib_thickness      = 1.8e-3;
      g.junction_thickness = 3.1e-3;
      g.junction_size      = 3.1e-3;
      g.provenance         = {
        "TG1: Tensar TriAx TX160-like triaxial geogrid.",
        common,
        "Pitch 40 mm: TX160 data sheet, taken as the node-to-node distance of the triangular lattice.",
        "Rib 1.1 mm wide x 1.8 mm deep: TX160 diagonal mid-rib; the transverse rib (1.3 x 1.5 mm) is not "
        "used (one rib section for all three directions).",
        "Junction thickness 3.1 mm: TX160 node thickness.",
        "Junction size 3.1 mm: assumed equal to the node thickness (not on the data sheet).",
        "Orientation: one rib family along MD (x); the product's transverse family runs across the roll, "
        "which a rotation of 30 or 90 degrees gives."};
    }
    else
      AssertThrow(false,
                  ExcMessage("Geogrid/Preset '" + name +
                             "' is unknown: choose BG1 (SS20-like biaxial), BG2 (BX1100-like biaxial) or TG1 "
                             "(TX160-like triaxial)."));
    g.validate();
    return g;
  }


  std::size_t GeogridSheet::n_junctions() const
  {
    return static_cast<std::size_t>(std::count(role.begin(), role.end(), Role::junction));
  }


  GeogridSheet build_geogrid_sheet(const GeogridGeometry &g,
                                   const double           x0,
                                   const double           x1,
                                   const double           y0,
                                   const double           y1,
                                   const double           z0,
                                   const double           clamp_width,
                                   const double           angle)
  {
    g.validate();
    AssertThrow(std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1) &&
                  std::isfinite(z0) && x1 > x0 && y1 > y0,
                ExcMessage("The geogrid rectangle [" + mm(x0) + ", " + mm(x1) + "] x [" + mm(y0) + ", " + mm(y1) +
                           "] mm is empty: it needs x1 > x0 and y1 > y0 (check the box size)" + of_grid(g) + "."));
    AssertThrow(std::isfinite(clamp_width) && clamp_width >= 0.,
                ExcMessage("The geogrid clamp width must be >= 0 mm, got " + mm(clamp_width) + " mm" + of_grid(g) +
                           "."));
    AssertThrow(std::isfinite(angle), ExcMessage("The geogrid rotation angle must be finite" + of_grid(g) + "."));

    const Lattice l      = lattice_of(g);
    const double  width  = x1 - x0, height = y1 - y0;
    const Vec3    middle = {0.5 * (x0 + x1), 0.5 * (y0 + y1), z0};
    // Closed rectangle, up to round-off in the node positions.
    const double tolerance = 1e-9 * std::max(width, height);
    const double cos_angle = std::cos(angle), sin_angle = std::sin(angle);

    // Every node within the half-diagonal of the centre lies in this index range: |j| rows
    // away, and |i| along a row (a2 shifts a row by at most |j| pitch_md / 2).
    const double reach = 0.5 * std::hypot(width, height);
    const double j_max = std::ceil(reach / g.pitch_xmd()) + 1.;
    const double i_max = std::ceil(reach / g.pitch_md()) + j_max + 1.;
    AssertThrow((2. * i_max + 1.) * (2. * j_max + 1.) <= 4e7,
                ExcMessage("The geogrid rectangle " + mm(width) + " x " + mm(height) + " mm is too large for node " +
                           "spacing " + mm(g.pitch_md()) + " x " + mm(g.pitch_xmd()) +
                           " mm: check the units (the API takes m)" + of_grid(g) + "."));
    const int ni = static_cast<int>(i_max), nj = static_cast<int>(j_max);
    const int row_length = 2 * ni + 1;

    const auto position = [&](const int i, const int j, const double *centre) {
      const Vec3 local = (i - centre[0]) * l.a1 + (j - centre[1]) * l.a2;
      return Vec3{middle.x + cos_angle * local.x - sin_angle * local.y,
                  middle.y + sin_angle * local.x + cos_angle * local.y,
                  z0};
    };
    const auto inside = [&](const Vec3 &p) {
      return p.x >= x0 - tolerance && p.x <= x1 + tolerance && p.y >= y0 - tolerance && p.y <= y1 + tolerance;
    };

    // The centre candidate that keeps the most nodes; the first on ties.
    int         best       = 0;
    std::size_t best_count = 0;
    for (int k = 0; k < 4; ++k)
    {
      std::size_t count = 0;
      for (int j = -nj; j <= nj; ++j)
        for (int i = -ni; i <= ni; ++i)
          count += inside(position(i, j, l.candidate[k]));
      if (count > best_count)
      {
        best       = k;
        best_count = count;
      }
    }

    GeogridSheet sheet;
    const auto   add_sphere = [&](const Vec3 &p, const double radius, const GeogridSheet::Role role) {
      sheet.centre.push_back(p);
      sheet.radius.push_back(radius);
      sheet.role.push_back(role);
      const double to_edge = std::max(0., std::min({p.x - x0, x1 - p.x, p.y - y0, y1 - p.y}));
      sheet.on_edge.push_back(to_edge < clamp_width ? 1 : 0);
      return static_cast<std::uint32_t>(sheet.centre.size() - 1);
    };

    constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> node_at(static_cast<std::size_t>(row_length) * (2 * nj + 1), none);
    const auto                 slot = [&](const int i, const int j) {
      return static_cast<std::size_t>(j + nj) * row_length + (i + ni);
    };
    const double r_junction = 0.5 * g.junction_sphere_diameter();
    for (int j = -nj; j <= nj; ++j)
      for (int i = -ni; i <= ni; ++i)
      {
        const Vec3 p = position(i, j, l.candidate[best]);
        if (inside(p))
          node_at[slot(i, j)] = add_sphere(p, r_junction, GeogridSheet::Role::junction);
      }

    // Ribs: from each kept node to its kept neighbours in the positive lattice directions, so
    // each rib once; rib order follows node order.
    std::vector<int> rib_family; // lattice direction d of each rib
    for (int j = -nj; j <= nj; ++j)
      for (int i = -ni; i <= ni; ++i)
        if (node_at[slot(i, j)] != none)
          for (int d = 0; d < l.n_directions; ++d)
          {
            const int i_b = i + l.step[d][0], j_b = j + l.step[d][1];
            if (i_b < -ni || i_b > ni || j_b < -nj || j_b > nj || node_at[slot(i_b, j_b)] == none)
              continue;
            GeogridSheet::Rib rib;
            rib.node_a    = node_at[slot(i, j)];
            rib.node_b    = node_at[slot(i_b, j_b)];
            const Vec3 ab = sheet.centre[rib.node_b] - sheet.centre[rib.node_a];
            rib.length    = norm(ab);
            rib.direction = (1. / rib.length) * ab;
            sheet.ribs.push_back(rib);
            rib_family.push_back(d);
          }
    AssertThrow(!sheet.ribs.empty(),
                ExcMessage("The geogrid rectangle " + mm(width) + " x " + mm(height) +
                           " mm holds no complete rib for node spacing " + mm(g.pitch_md()) + " x " +
                           mm(g.pitch_xmd()) + " mm: enlarge the geogrid area or reduce the aperture/pitch" +
                           of_grid(g) + "."));

    // Rib spheres: n from the rib family's nominal length (not the rounded-off actual one, so
    // that all ribs of a family get the same n), centres at the midpoints of n equal parts of
    // the clear length between the junction spheres.
    unsigned int n_per_direction[3] = {0, 0, 0};
    for (int d = 0; d < l.n_directions; ++d)
      n_per_direction[d] = g.n_rib_spheres(nominal_rib_length(l, d));
    double n_total = static_cast<double>(sheet.centre.size());
    for (const int d : rib_family)
      n_total += n_per_direction[d];
    AssertThrow(n_total < static_cast<double>(none),
                ExcMessage("The geogrid sheet would have " + std::to_string(static_cast<long long>(n_total)) +
                           " spheres, more than 32-bit indices hold: reduce the geogrid area" + of_grid(g) + "."));
    const double r_rib = 0.5 * g.rib_sphere_diameter_used();
    for (std::uint32_t r = 0; r < sheet.ribs.size(); ++r)
    {
      const GeogridSheet::Rib rib = sheet.ribs[r];
      const unsigned int n        = n_per_direction[rib_family[r]];
      const double       part     = (rib.length - 2. * r_junction) / n;
      std::uint32_t      previous = rib.node_a;
      for (unsigned int k = 0; k < n; ++k)
      {
        const Vec3 p = sheet.centre[rib.node_a] + (r_junction + (k + 0.5) * part) * rib.direction;
        const std::uint32_t index = add_sphere(p, r_rib, GeogridSheet::Role::rib);
        sheet.bonds.push_back({previous, index, r});
        previous = index;
      }
      sheet.bonds.push_back({previous, rib.node_b, r});
    }
    return sheet;
  }

  GeogridSheet clamp_outside(const GeogridSheet &sheet, const double x0, const double x1, const double y0,
                             const double y1)
  {
    const auto inside = [&](const std::uint32_t i) {
      const Vec3 &p = sheet.centre[i];
      return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1;
    };
    // A rib is kept when any sphere of its bond chain (its junctions included) is inside.
    std::vector<std::uint8_t> keep_rib(sheet.n_ribs(), 0);
    for (const GeogridSheet::Bond &b : sheet.bonds)
      if (inside(b.a) || inside(b.b))
        keep_rib[b.rib] = 1;
    std::vector<std::uint8_t> keep_sphere(sheet.n_spheres(), 0);
    for (const GeogridSheet::Bond &b : sheet.bonds)
      if (keep_rib[b.rib])
        keep_sphere[b.a] = keep_sphere[b.b] = 1;

    constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> new_index(sheet.n_spheres(), none);
    GeogridSheet               out;
    for (std::uint32_t i = 0; i < sheet.n_spheres(); ++i)
      if (keep_sphere[i])
      {
        new_index[i] = static_cast<std::uint32_t>(out.centre.size());
        out.centre.push_back(sheet.centre[i]);
        out.radius.push_back(sheet.radius[i]);
        out.role.push_back(sheet.role[i]);
        out.on_edge.push_back(inside(i) ? 0 : 1);
      }
    std::vector<std::uint32_t> new_rib(sheet.n_ribs(), none);
    for (std::uint32_t r = 0; r < sheet.n_ribs(); ++r)
      if (keep_rib[r])
      {
        new_rib[r]                = static_cast<std::uint32_t>(out.ribs.size());
        GeogridSheet::Rib rib     = sheet.ribs[r];
        rib.node_a                = new_index[rib.node_a];
        rib.node_b                = new_index[rib.node_b];
        out.ribs.push_back(rib);
      }
    for (const GeogridSheet::Bond &b : sheet.bonds)
      if (keep_rib[b.rib])
        out.bonds.push_back({new_index[b.a], new_index[b.b], new_rib[b.rib]});
    AssertThrow(!out.ribs.empty(), ExcMessage("No geogrid rib reaches into the rectangle [" + mm(x0) + ", " + mm(x1) +
                                              "] x [" + mm(y0) + ", " + mm(y1) + "] mm."));
    return out;
  }
} // namespace interlock::dem
