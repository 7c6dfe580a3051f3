#include <dem/bond_statistics.h>

#include <cmath>
#include <map>
#include <utility>

namespace interlock::dem
{
  std::vector<BondReport> bond_reports(const Simulation &simulation)
  {
    const BondSet          &bonds = simulation.bonds();
    const auto             &x     = simulation.spheres().position;
    std::vector<BondReport> out(bonds.size());
    for (std::size_t k = 0; k < bonds.size(); ++k)
    {
      const ParallelBond &law = simulation.bond_laws()[bonds.law[k]];
      const BondState     st  = bonds.state[k];
      const double        d   = norm(x[bonds.b[k]] - x[bonds.a[k]]);
      const double        stretch = d - bonds.rest_length[k];
      const double        soften  = softening_factor(stretch, softening_inverse_length(law, bonds.rest_length[k]));
      BondReport          r{};
      r.strain = stretch / bonds.rest_length[k];
      if (bonds.intact[k] & parallel_intact)
      {
        const double fn = law.normal_stiffness * bonds.section[k].area * stretch * soften;
        double       sigma, tau;
        parallel_bond_stresses(bonds.section[k], st, fn, law.moment_contribution, sigma, tau);
        r.normal_force += fn;
        r.tensile_ratio   = std::isfinite(law.tensile_strength) ? sigma / law.tensile_strength : 0.;
        r.shear_ratio     = std::isfinite(law.shear_strength) ? tau / law.shear_strength : 0.;
        r.twisting_moment = std::abs(st.twisting_moment);
        r.bending_moment  = norm(st.bending_moment);
      }
      if (bonds.intact[k] & contact_intact)
        r.normal_force += law.contact_normal_stiffness * stretch * soften;
      r.shear_force = norm(st.shear_force + st.contact_shear_force);
      out[k]        = r;
    }
    return out;
  }

  std::vector<BondGroupStatistics> bond_group_statistics(const Simulation &simulation)
  {
    const BondSet                          &bonds   = simulation.bonds();
    const std::vector<BondReport>           reports = bond_reports(simulation);
    std::map<std::uint32_t, BondGroupStatistics> groups;
    // Per (group, rib): Σ(d − d₀) and Σ d₀.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<double, double>> ribs;
    for (std::size_t k = 0; k < bonds.size(); ++k)
    {
      BondGroupStatistics &g = groups[bonds.group[k]];
      g.group                = bonds.group[k];
      ++g.n_bonds;
      if (bonds.intact[k] == 0)
        ++g.n_broken;
      else
      {
        if (simulation.bond_laws()[bonds.law[k]].has_parallel_bond() && !(bonds.intact[k] & parallel_intact))
          ++g.n_parallel_broken;
        const double f = std::hypot(reports[k].normal_force, reports[k].shear_force);
        g.mean_force += f;
        g.max_force = std::max(g.max_force, f);
      }
      if (bonds.rib[k] != BondSet::no_rib)
      {
        auto &r = ribs[{bonds.group[k], bonds.rib[k]}];
        r.first += reports[k].strain * bonds.rest_length[k];
        r.second += bonds.rest_length[k];
      }
    }
    for (auto &[id, g] : groups)
      if (g.n_bonds > g.n_broken)
        g.mean_force /= static_cast<double>(g.n_bonds - g.n_broken);
    for (const auto &[key, sums] : ribs)
    {
      BondGroupStatistics &g      = groups[key.first];
      const double         strain = sums.first / sums.second;
      ++g.n_ribs;
      g.mean_rib_strain += strain;
      if (std::abs(strain) > std::abs(g.max_rib_strain))
        g.max_rib_strain = strain;
    }
    std::vector<BondGroupStatistics> out;
    for (auto &[id, g] : groups)
    {
      if (g.n_ribs > 0)
        g.mean_rib_strain /= static_cast<double>(g.n_ribs);
      out.push_back(g);
    }
    return out;
  }
} // namespace interlock::dem
