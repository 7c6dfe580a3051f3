// Timing driver for bench/bond_cost.sh: the cost of a parallel bond per bond-step on a
// 300 × 300 mm TG1 sheet (4001 spheres, 4104 bonds), against the cost of a sphere–sphere
// contact per contact-step on a cubic lattice of the same number of spheres. Not a test.
//
//   bond_cost_bench [steps=20000] [repeats=3]
//
// Each cost is a difference of two runs of the same spheres, so that what every sphere costs
// (integration, neighbour-list bookkeeping) cancels:
//   bond    = (sheet with bonds − same spheres without bonds) / (bonds × steps),
//   contact = (lattice overlapping by 1 % of a diameter − same lattice spaced apart beyond the skin)
//             / (contacts × steps).
// Both systems vibrate slightly (random velocities of 1 mm/s) so that nothing is at rest.
// Best of `repeats` for each run (the machine is shared).

#include <dem/geogrid_model.h>
#include <dem/simulation.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>

using namespace interlock::dem;

namespace
{
  ContactModel contacts()
  {
    LinearSpring l;
    l.normal_stiffness     = 1.77e7; // the seed's geogrid k_n (Table 1)
    l.tangential_stiffness = 1.77e7;
    l.friction             = 0.5;
    return ContactModel::linear(l, l);
  }

  ParallelBond bond()
  {
    ParallelBond b;
    b.radius_multiplier = 0.5;
    b.normal_stiffness  = 1.5e11; // Pa/m, of the order of the BX1100 calibration
    b.shear_stiffness   = 1.5e11;
    b.tensile_strength  = 3e8;
    b.shear_strength    = 3e8;
    return b;
  }

  void jiggle(Simulation &sim, const unsigned int seed)
  {
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> u(-1e-3, 1e-3);
    for (std::size_t i = 0; i < sim.spheres().size(); ++i)
      sim.spheres().velocity[i] = {u(rng), u(rng), u(rng)};
  }

  /** Seconds per step, best of @p repeats runs of @p steps after a warm-up. */
  double seconds_per_step(Simulation &sim, const int steps, const int repeats)
  {
    sim.run_steps(steps / 10);
    double best = 1e300;
    for (int r = 0; r < repeats; ++r)
    {
      const auto start = std::chrono::steady_clock::now();
      sim.run_steps(steps);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return best / steps;
  }

  std::unique_ptr<Simulation> sheet(const bool with_bonds, const double dt)
  {
    SimulationSettings s;
    s.time_step = dt;
    s.gravity   = {};
    s.skin      = 0.2e-3; // the same for both sheets (the default follows the radii)
    auto               sim   = std::make_unique<Simulation>(contacts(), s);
    const GeogridSheet sheet = build_geogrid_sheet(geogrid_preset("TG1"), 0., 0.3, 0., 0.3, 0.);
    const std::uint8_t law   = sim->add_bond_law(bond());
    if (with_bonds)
      add_geogrid(*sim, sheet, 800., law, 0, 0);
    else
      for (std::size_t i = 0; i < sheet.n_spheres(); ++i)
        sim->spheres().add(i, sheet.centre[i], 0.5 * sheet.radius[i], 6400.); // no pairs; the same masses
    jiggle(*sim, 1);
    sim->setup();
    return sim;
  }

  /**
   * A cubic lattice of @p n³ spheres, each moving at its own constant random velocity (1 mm/s,
   * prescribed: Motion::fixed). Free, an overlapping lattice with nothing around it flies apart
   * within the warm-up, and what is timed is then open candidate pairs, not contacts.
   */
  std::unique_ptr<Simulation> lattice(const int n, const double spacing, const double r, const double dt)
  {
    SimulationSettings s;
    s.time_step = dt;
    s.gravity   = {};
    s.skin      = 0.1 * r;
    auto sim    = std::make_unique<Simulation>(contacts(), s);
    int  id     = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          sim->spheres().add(id++, {i * spacing, j * spacing, k * spacing}, r, 800.);
    jiggle(*sim, 2);
    for (std::size_t i = 0; i < sim->spheres().size(); ++i)
      sim->spheres().fix(i, sim->spheres().velocity[i]);
    sim->setup();
    return sim;
  }
} // namespace

int main(int argc, char **argv)
{
  const int steps   = argc > 1 ? std::atoi(argv[1]) : 20000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;

  // One time step for all runs: 0.15 of the bonded sheet's critical step.
  double dt = 0.;
  {
    SimulationSettings s;
    s.time_step = 1e-30;
    Simulation probe(contacts(), s);
    const GeogridSheet g = build_geogrid_sheet(geogrid_preset("TG1"), 0., 0.3, 0., 0.3, 0.);
    add_geogrid(probe, g, 800., probe.add_bond_law(bond()), 0, 0);
    probe.setup();
    dt = 0.15 * probe.critical_time_step();
  }

  auto         bonded   = sheet(true, dt);
  auto         unbonded = sheet(false, dt);
  const double t_bonded = seconds_per_step(*bonded, steps, repeats);
  const double t_free   = seconds_per_step(*unbonded, steps, repeats);
  const double n_bonds  = static_cast<double>(bonded->bonds().size());
  if (unbonded->n_candidate_pairs() != 0 || bonded->n_candidate_pairs() != 0)
  {
    std::fprintf(stderr, "bond_cost: the sheets have candidate pairs (%zu bonded, %zu unbonded): their cost would "
                 "enter the bond's\n", bonded->n_candidate_pairs(), unbonded->n_candidate_pairs());
    return 1;
  }
  const double bond_ns  = 1e9 * (t_bonded - t_free) / n_bonds;

  const int    n = 16; // 4096 spheres
  const double r = 0.8e-3;
  auto         touching = lattice(n, 2. * r * (1. - 1e-2), r, dt);
  auto         apart    = lattice(n, 3. * r, r, dt);
  const double n_contacts = static_cast<double>(touching->contacts().size());
  const double t_touch    = seconds_per_step(*touching, steps, repeats);
  const double t_apart    = seconds_per_step(*apart, steps, repeats);
  const double contact_ns = 1e9 * (t_touch - t_apart) / n_contacts;
  if (touching->contacts().size() != n_contacts || !apart->contacts().empty())
  {
    std::fprintf(stderr, "bond_cost: the lattice's contacts changed during the runs (%zu of %.0f touching, %zu apart):"
                 " the contact cost would not be a contact's; shorten STEPS\n", touching->contacts().size(),
                 n_contacts, apart->contacts().size());
    return 1;
  }

  std::printf("bond_cost spheres %zu bonds %.0f steps %d ns_per_bond_step %.2f sheet_ns_per_sphere_step %.2f "
              "unbonded_ns_per_sphere_step %.2f\n",
              bonded->spheres().size(), n_bonds, steps, bond_ns, 1e9 * t_bonded / bonded->spheres().size(),
              1e9 * t_free / unbonded->spheres().size());
  std::printf("contact_cost spheres %zu contacts %.0f ns_per_contact_step %.2f\n", touching->spheres().size(),
              n_contacts, contact_ns);
  std::printf("RESULT bond_ns %.2f contact_ns %.2f ratio %.2f (bond broken: %zu)\n", bond_ns, contact_ns,
              bond_ns / contact_ns, bonded->n_broken_bonds());
  return 0;
}
