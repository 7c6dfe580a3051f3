// Timing driver for bench/clump_pack.sh: a dense settled pack of rigid clumps (default 10,648
// grains of the shipped 8-sphere template basalt_typical_a, d_eq = 6 mm) in a closed box under
// gravity, or as many free spheres settled the same way: `lattice`, of the members' mean radius
// in columns with about as few contacts per sphere as the clumps (the overhead reference), or
// `spheres`, a random dense pack with about eight times as many. Not a test.
//
//   clump_pack_bench clumps|lattice|spheres [n_grains=10648] [settle_steps=80000] [timed_steps=2000] [yade_file]
//
// Settling (all threads, not timed): settle_steps under tenfold gravity with dashpots, then a
// quarter as many at g, still with dashpots. Then one timed window of timed_steps at the
// workload's law (no damping) on each thread count from 1 to OMP_NUM_THREADS, first with the
// full fixed Verlet skin, then with the adaptive one (SimulationSettings::adaptive_skin), one
// output line each. "agitation" is the kinetic energy per body over its weight times d_eq (≪ 1 at rest).
//
// With yade_file, the members before the timed windows (x, y, z, r, clump) are written there,
// so that bench/clump_pack_yade.py times YADE on the same state.
//
// Environment: STATE=file loads the settled pack from the file when it exists and saves it
// there after settling when it does not (to time two builds on one state).
//
// Contacts: linear springs k_n 4.82e5, k_t 2.41e5 N/m, μ 0.69, no damping (the peer workload's
// law of ../shared/bench/); ρ 2100 kg/m³; Δt 0.9 × 0.2 × the critical step.

#include <dem/clump.h>
#include <dem/granular_box.h>
#include <dem/specimen.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

#ifndef INTERLOCK_SOURCE_DIR
#  define INTERLOCK_SOURCE_DIR "."
#endif

using namespace interlock::dem;

namespace
{
  constexpr double d_eq = 0.006, density = 2100., g = 9.81;
  // The settling (not timed): gravity raised tenfold and dashpots of c = 2ζ = 0.6 (restitution
  // ≈ 0.37) close the lattice's gaps and damp the collisions; then g, still damped; the peer's
  // law only for the timed windows.
  constexpr double settle_gravity = 10., settle_damping = 0.6;

  /** The peer workload's law; @p damping c = 2ζ for the settling. */
  ContactModel peer_contacts(const double damping = 0.)
  {
    LinearSpring l;
    l.normal_stiffness     = 4.82e5;
    l.tangential_stiffness = 2.41e5;
    l.friction             = 0.69;
    l.damping              = damping;
    return ContactModel::linear(l, l);
  }

  /** Kinetic energy per body over its weight times d_eq: ≪ 1 when the pack has come to rest. */
  double agitation(const Simulation &sim, const double m_body, const std::size_t n_bodies)
  {
    return sim.energies().kinetic() / (n_bodies * m_body * g * d_eq);
  }

  /**
   * Grains on a dense lattice: turned from the body frame by random angles up to 0.05 rad, at
   * spacings of the body-frame extents plus what such a turn can add and a 2 % gap, which the
   * settling closes.
   */
  std::unique_ptr<Simulation> clump_pack(const int n_side, const ClumpBody &shape, const SimulationSettings &s,
                                         Vec3 &box_hi)
  {
    auto         sim     = std::make_unique<Simulation>(peer_contacts(settle_damping), s);
    const double max_turn = 0.05;
    Vec3         spacing;
    for (int a = 0; a < 3; ++a)
    {
      double lo = 1e300, hi = -1e300;
      for (std::size_t m = 0; m < shape.member_offset.size(); ++m)
      {
        lo = std::min(lo, shape.member_offset[m][a] - shape.member_radius[m]);
        hi = std::max(hi, shape.member_offset[m][a] + shape.member_radius[m]);
      }
      spacing[a] = 1.02 * (hi - lo + 2. * max_turn * shape.bounding_radius());
    }
    box_hi            = {n_side * spacing.x, n_side * spacing.y, 1.2 * n_side * spacing.z};
    const auto   body = sim->add_clump_body(shape);
    std::mt19937_64                        rng(5);
    std::uniform_real_distribution<double> u(0., 1.);
    std::uint64_t                          id = 0;
    for (int k = 0; k < n_side; ++k)
      for (int j = 0; j < n_side; ++j)
        for (int i = 0; i < n_side; ++i)
        {
          const Quaternion axis = uniform_rotation(u(rng), u(rng), u(rng));
          const Quaternion turn = Quaternion::from_axis_angle(rotate(axis, {1., 0., 0.}), max_turn * u(rng));
          sim->add_clump(body, density, {(i + 0.5) * spacing.x, (j + 0.5) * spacing.y, (k + 0.5) * spacing.z},
                         turn, id);
          id += shape.member_offset.size();
        }
    return sim;
  }

  /**
   * As many free spheres as the clumps have members. @p random false: of the members' mean
   * radius on a cubic lattice with 5 % gaps, which settles into straight columns with about as
   * few contacts per sphere as the settled clump pack (the overhead reference). @p random true:
   * radii uniform within ±10 % of the mean on a loose lattice (spacing 3 r), each sphere shifted
   * at random by up to 0.3 r along each axis, which settles into a random dense pack with
   * about eight times as many contacts per sphere (the cost of contact-rich packs).
   */
  std::unique_ptr<Simulation> sphere_pack(const std::size_t n, const double r, const bool random,
                                          const SimulationSettings &s, Vec3 &box_hi)
  {
    auto         sim     = std::make_unique<Simulation>(peer_contacts(settle_damping), s);
    const int    n_side  = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
    const double spacing = (random ? 3. : 2.1) * r;
    box_hi = {n_side * spacing, n_side * spacing, 1.2 * n_side * spacing};
    std::mt19937_64                        rng(7);
    std::uniform_real_distribution<double> u(-1., 1.);
    std::size_t id = 0;
    for (int k = 0; k < n_side && id < n; ++k)
      for (int j = 0; j < n_side && id < n; ++j)
        for (int i = 0; i < n_side && id < n; ++i, ++id)
        {
          const Vec3 site{(i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing};
          if (random)
            sim->spheres().add(id, site + 0.3 * r * Vec3{u(rng), u(rng), u(rng)}, r * (1. + 0.1 * u(rng)), density);
          else
            sim->spheres().add(id, site, r, density);
        }
    return sim;
  }
} // namespace

int main(int argc, char **argv)
{
  try
  {
    dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
    const std::string mode = argc > 1 ? argv[1] : "clumps";
    AssertThrow(mode == "clumps" || mode == "lattice" || mode == "spheres",
                dealii::ExcMessage("usage: clump_pack_bench clumps|lattice|spheres [n_grains] [settle] [timed] [yade_file]"));
    const long        n_grains  = argc > 2 ? std::stol(argv[2]) : 10648;
    const long        settle    = argc > 3 ? std::stol(argv[3]) : 80000;
    const long        timed     = argc > 4 ? std::stol(argv[4]) : 2000;
    const std::string yade_file = argc > 5 ? argv[5] : "";
    const int   n_side   = static_cast<int>(std::lround(std::cbrt(static_cast<double>(n_grains))));

    const ClumpShape  source = read_clump_shape(INTERLOCK_SOURCE_DIR "/data/templates/basalt_typical_a_s08.csv");
    const ClumpBody   body0  = make_clump_body(source);
    const ClumpBody   shape  = scaled(body0, d_eq / body0.equivalent_diameter());
    double            r_mean = 0.;
    for (const double r : shape.member_radius)
      r_mean += r / shape.member_radius.size();

    // Δt = 0.9 × safety (0.2) × the critical step of Simulation (clumps: translation and
    // rotation about the least axis with the bounding radius as lever; spheres: rotation).
    const double m_grain = density * shape.solid_volume;
    const bool   free_spheres = mode != "clumps";
    const double dt_crit = free_spheres ?
                             std::sqrt(0.4 * density * 4. / 3. * M_PI * std::pow(0.9 * r_mean, 3) / 4.82e5) :
                             std::min(std::sqrt(m_grain / 4.82e5),
                                      std::sqrt(density * shape.solid_volume / shape.volume * shape.principal_moments.x /
                                                (4.82e5 * std::pow(shape.bounding_radius(), 2))));
    SimulationSettings settings;
    settings.time_step = 0.9 * 0.2 * dt_crit;
    settings.adaptive_skin = true; // for the settling; the timed windows run both ways

    Vec3 hi;
    auto sim = free_spheres ? sphere_pack(static_cast<std::size_t>(n_side) * n_side * n_side * shape.member_radius.size(),
                                  r_mean, mode == "spheres", settings, hi) :
                 clump_pack(n_side, shape, settings, hi);
    for (const Wall &w : box_walls({0., 0., 0.}, hi))
      sim->walls().push_back(w);

    const double dt = settings.time_step;
    const int max_threads = set_threads(0);
    const double body_mass  = free_spheres ? density * 4. / 3. * M_PI * std::pow(r_mean, 3) : m_grain;
    const std::size_t bodies = free_spheres ? sim->spheres().size() : sim->clumps().size();
    // STATE=file: the settled pack is loaded from there when the file exists (so that two builds
    // time the same state), and saved there after settling when it does not.
    const char *const state = std::getenv("STATE");
    double            after_10g = std::nan("");
    if (state != nullptr && std::ifstream(state).good())
    {
      const std::size_t built_spheres = sim->spheres().size(), built_clumps = sim->clumps().size();
      sim->load_state(state);
      AssertThrow(sim->spheres().size() == built_spheres && sim->clumps().size() == built_clumps,
                  dealii::ExcMessage("STATE=" + std::string(state) + " holds another pack (" +
                                     std::to_string(sim->spheres().size()) + " spheres, " +
                                     std::to_string(sim->clumps().size()) + " clumps) than mode " + mode +
                                     " builds: remove the file or name another one."));
      std::cerr << "clump_pack_bench: settled pack loaded from " << state << '\n';
    }
    else
    {
      // A dense settled pack: the settle steps under raised gravity with dashpots, then a quarter
      // as many at g, still damped (the pack eases without bouncing), then the workload's law.
      sim->set_gravity({0., 0., -settle_gravity * g});
      sim->setup();
      sim->run_steps(settle);
      after_10g = agitation(*sim, body_mass, bodies);
      sim->set_gravity({0., 0., -g});
      sim->run_steps(settle / 4);
      if (state != nullptr)
        sim->save_state(state);
    }
    sim->set_gravity({0., 0., -g}); // the windows at g, loaded or settled (saved states hold no gravity)
    sim->set_contact_model(peer_contacts());
    if (!yade_file.empty())
    {
      // Member spheres with their clump index, and the box, for bench/clump_pack_yade.py.
      std::ofstream out(yade_file);
      out.precision(17);
      out << hi.x << ',' << hi.y << ',' << hi.z << ',' << dt << ",-1\n";
      const SphereSet &s = sim->spheres();
      for (std::size_t i = 0; i < s.size(); ++i)
        out << s.position[i].x << ',' << s.position[i].y << ',' << s.position[i].z << ',' << s.radius[i] << ','
            << static_cast<long>(s.clump[i] == SphereSet::no_clump ? -1 : static_cast<long>(s.clump[i])) << '\n';
    }
    // The timed windows one after the other, on 1 thread up to all of them.
    for (const bool adaptive : {false, true})
      for (int threads = 1; threads <= max_threads; ++threads)
      {
        sim->set_adaptive_skin(adaptive);
        set_threads(static_cast<unsigned int>(threads));
        // One neighbour rebuild timed on its own (binning, locality sort, pairs, history carried).
        const auto rebuild_start = std::chrono::steady_clock::now();
        sim->rebuild_now();
        const double rebuild_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - rebuild_start).count();
        const auto          start    = std::chrono::steady_clock::now();
        const std::uint64_t before   = sim->n_neighbor_rebuilds();
        const StageTimes    stages_before = sim->stage_times();
        sim->run_steps(timed);
        const StageTimes &stages_after = sim->stage_times();
        // Shares of the window's run_steps() time. The clump stage's share bounds the clumps' own
        // cost from above: the same spheres with the same pairs and contacts, free, would skip
        // that stage and add only their own kick and drift (which members skip in pass 2).
        const double window = stages_after.total - stages_before.total;
        auto share = [&](const double end, const double begin) { return (end - begin) / window; };
        const double clump_share = share(stages_after.clumps, stages_before.clumps);
        const std::uint64_t rebuilds = sim->n_neighbor_rebuilds() - before;
        const double seconds   = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double n_spheres = static_cast<double>(sim->spheres().size());
        const double n_bodies  = static_cast<double>(bodies);
        std::cout << "mode " << mode << " skin_mode " << (adaptive ? "adaptive" : "fixed") << " threads " << threads
                  << " bodies " << n_bodies << " spheres " << n_spheres
                  << " dt " << dt << " timed_steps " << timed << " seconds " << seconds << " ns_per_sphere_step "
                  << 1e9 * seconds / (n_spheres * timed) << " ns_per_body_step " << 1e9 * seconds / (n_bodies * timed)
                  << " contacts_per_sphere " << static_cast<double>(sim->contacts().size()) / n_spheres
                  << " candidates_per_sphere " << static_cast<double>(sim->n_candidate_pairs()) / n_spheres
                  << " rebuilds_in_window " << rebuilds << " skin " << sim->skin() << " seconds_per_rebuild "
                  << rebuild_seconds
                  << " bytes_per_sphere "
                  << sim->memory_consumption() / n_spheres << " agitation_10g " << after_10g
                  << " agitation_timed " << agitation(*sim, body_mass, bodies)
                  << " share_pairs " << share(stages_after.pairs, stages_before.pairs)
                  << " share_spheres " << share(stages_after.spheres, stages_before.spheres)
                  << " share_clumps " << clump_share
                  << " share_rebuilds " << share(stages_after.rebuilds, stages_before.rebuilds)
                  << " share_other " << share(stages_after.other(), stages_before.other())
                  << " overhead_same_contacts " << 1. / (1. - clump_share) << std::endl;
      }
  }
  catch (const std::exception &e)
  {
    std::cerr << "clump_pack_bench: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
