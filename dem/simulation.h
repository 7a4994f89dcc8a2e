#pragma once
// The DEM step loop: velocity Verlet for translation and rotation of spheres, Hertz-Mindlin-Tsuji
// contacts, lubrication (optional), Stokes drag (optional), gravity, periodic directions, rigid
// groups of glued grains (imposed velocity or servo) and flat walls.
//
// A scene fills the particles, adds groups and walls, then calls step() or run(). The kernels are
// chosen once, at initialise(): the pair loop is a template instantiated for dry and lubricated
// pairs, the per-grain loop for with/without drag; nothing is allocated or looked up per step.
// Forces are accumulated over a half list into one buffer per partition of the rows, one
// partition per OpenMP thread at initialise() (deterministic for a fixed partition count: a
// restarted run repeats the uninterrupted one bit for bit). The partitions are run by one thread
// or the team, chosen per step (thread_governor.h), without changing a bit of the result.

#include "dem/contact/drag.h"
#include "dem/contact/hertz_mindlin.h"
#include "dem/contact/lubrication.h"
#include "dem/domain.h"
#include "dem/neighbour_list.h"
#include "dem/particles.h"
#include "dem/thread_governor.h"
#include "dem/timestep.h"
#include "dem/walls.h"

#include <functional>
#include <string>
#include <vector>

namespace viscol::dem
{
struct SimulationSettings
{
  Domain domain;
  ContactModel contact;
  Lubrication lubrication;           // eta_f = 0: dry (the list shrinks to contact range)
  StokesDrag drag;
  Vec3 gravity;                      // m/s^2
  double dt = 1e-7;                  // s
  double skin = 0;                   // m, Verlet skin (0: 0.1 of the smallest diameter)
  double impact_speed = 1;           // m/s, largest expected impact speed for the time step
  double time_step_safety = 0.2;     // -, see timestep.h
  bool allow_unstable_time_step = false;  // true: warn instead of refusing dt > dt_max
  double max_overlap_fraction = 0.2; // -, blow-up: overlap beyond this fraction of the smaller R
  double max_speed = 1e3;            // m/s, blow-up: runaway (also catches NaN)
  bool adaptive_threads = true;      // one thread while the team is slower (thread_governor.h)
};

/// One contact or lubricated pair at the current state (measurements and output, not the loop).
struct PairRecord
{
  std::size_t i, j;
  Vec3 branch;        // m, x_i - x_j (image as in the list)
  Vec3 contact_force; // N, on i
  Vec3 lubrication_force;  // N, on i
  double overlap;     // m (negative: gap)
};

class Simulation
{
public:
  explicit Simulation(SimulationSettings settings);

  ParticleSet& particles() { return p; }
  const ParticleSet& particles() const { return p; }
  const SimulationSettings& settings() const { return s; }
  SimulationSettings& mutable_settings() { return s; }  // before initialise() only
  /// Changes the contact law between steps (e.g. a stiffness ramp while preparing a packing).
  void set_contact_model(const ContactModel& c);
  /// Changes the time step between steps; refuses a step above the stable one (see initialise).
  /// Held lubrication (far forces, exact factors) is re-evaluated at the next step.
  void set_time_step(double dt);

  /// Glues `members` (free grains) to a new rigid group; returns its index.
  std::size_t add_rigid_group(const std::vector<std::size_t>& members, const RigidGroup& g);
  RigidGroup& rigid_group(std::size_t k) { return groups[k]; }
  const RigidGroup& rigid_group(std::size_t k) const { return groups[k]; }
  std::size_t n_rigid_groups() const { return groups.size(); }
  std::size_t add_flat_wall(const FlatWall& w);
  FlatWall& flat_wall(std::size_t k) { return walls[k]; }
  const FlatWall& flat_wall(std::size_t k) const { return walls[k]; }
  std::size_t n_flat_walls() const { return walls.size(); }

  /// Reorders the grains along the cell grid for memory locality. Only before initialise().
  void sort_spatially();
  /// Checks the time step, builds the list, evaluates the forces of the initial state.
  /// Called by the first step() when not called before. Throws InputError for dt > dt_max.
  void initialise();
  bool initialised() const { return ready; }
  void step();
  /// Runs n steps; calls `sample(*this)` after every `sample_every`-th step (0: never).
  void run(long n, long sample_every = 0,
           const std::function<void(const Simulation&)>& sample = {});

  double time() const { return t; }
  long step_count() const { return n_steps; }
  TimeStepEstimate time_step_estimate() const;
  /// lubrication.integration = automatic: fixes the scheme from time_step_estimate() (so after
  /// the scene has set dt and impact_speed); called by initialise(), resume() and the checkpoint
  /// reader, idempotent. The settings then hold explicit_forces or exact.
  void resolve_lubrication_integration();
  const NeighbourList& neighbour_list() const { return list; }
  double alpha() const { return s.contact.alpha; }

  /// Contacts per grain (overlap > 0) for the current state, grains and flat walls.
  std::vector<int> contact_counts() const;
  /// Every listed pair in contact or within gap_max, with its forces recomputed (history as is).
  std::vector<PairRecord> pairs() const;

  // Checkpoint access (io/hdf5): the state beyond particles, groups and walls.
  struct State
  {
    double& time;
    long& steps;
    NeighbourList& list;
    std::vector<double>& reference_x;  // positions at the last rebuild (x, y, z interleaved)
    std::vector<std::vector<double>>& wall_history;  // per flat wall: 3 per grain
    std::vector<Vec3>& wall_reference;  // wall points at the last rebuild
    std::vector<double>& far_held;  // 6 n: held far-pair lubrication force (3 n) and torque (3 n)
    long& far_wait;                 // force evaluations left that reuse far_held (explicit) or
                                    // steps left that reuse the exact sweep's factors
    std::vector<std::uint32_t>& sweep_entry;  // exact lubrication (lubrication_sweep)
    std::vector<std::uint32_t>& sweep_count;
    std::vector<double>& sweep_factor;
  };
  State state()
  {
    store_near_history();  // the list's histories current (a checkpoint writes them)
    return {t, n_steps, list, ref_x, wall_hist, wall_ref, far_held, far_wait,
            sweep_entry, sweep_count, sweep_factor};
  }
  /// Steps between the last two evaluations of the far lubrication pairs (explicit) or refreshes
  /// of the exact sweep's factors (1 without lubrication).
  long far_interval_in_use() const { return far_k; }
  /// Steps the far pairs' geometry was last held (explicit lubrication with
  /// dem/lubrication_far_geometry_accuracy > 0; 1 otherwise).
  long far_geometry_interval_in_use() const { return geo_k; }
  /// A point a run may be resumed from (Checkpointer::poll calls it, whether it writes or not):
  /// the held far-pair geometry, which a checkpoint does not carry, is refreshed at the next
  /// force evaluation, as it is in a run resumed here; so a resumed run follows the same
  /// trajectory bit for bit.
  void restart_point() { geo_wait = 0; }
  /// After restoring a state (io/hdf5): re-derive buffers; neither rebuilds nor evaluates.
  void resume();

  /// The partition count of the step (OpenMP threads at initialise(); 1 below 1000 grains).
  int thread_partitions() const { return n_threads; }
  /// Threads that run the next step (thread_governor.h).
  int active_thread_count() const { return active_threads; }
  const ThreadGovernor& thread_governor() const { return governor; }
  /// Runs the partitions on `threads` threads from the next step on, governor off (tests: the
  /// trajectory does not depend on it); 0 gives the choice back to the governor.
  void set_active_threads(int threads);
  /// Explicit lubrication: the near pairs by the per-row kernel (true) instead of the batched
  /// one (lubricated_pair_batch.h, the default). Both give the same forces to the bit; tests
  /// compare them.
  void set_per_row_lubricated_kernel(bool per_row) { lubricated_per_row = per_row; }

private:
  template <bool Lubricated, bool Indexed, bool Tangential>
  void pair_forces();
  template <bool Tangential>
  void lubrication_sweep();
  template <bool Drag>
  void body_forces();
  void wall_forces();
  void reduce_and_sum_groups();
  void compute_forces();
  void kick_half();
  void drift();
  void rebuild();
  void check_blow_up() const;
  void allocate_buffers();
  void check_time_step() const;
  void update_pair_constants();
  void store_near_history();
  [[noreturn]] void blow_up(const std::string& what, std::size_t i) const;

  SimulationSettings s;
  ParticleSet p;
  std::vector<RigidGroup> groups;
  std::vector<FlatWall> walls;
  NeighbourList list;
  HertzMindlinCoefficients hm;
  double lub_volume = 0;
  double range = 0;
  bool ready = false;
  double t = 0;
  long n_steps = 0;
  double max_disp2 = 0;           // largest squared displacement since the last rebuild
  std::vector<double> ref_x;      // 3 n
  std::vector<std::vector<double>> wall_hist;  // per wall: 3 n (hx, hy, hz interleaved)
  std::vector<std::vector<std::uint32_t>> wall_near;  // per wall: grains within reach
  std::vector<Vec3> wall_ref;
  std::vector<double> group_mass;
  std::vector<double> pair_kn, pair_eta_n;  // per list entry (Table 2 constants)
  std::vector<LubricationPairConstants> pair_lub;       // per list entry, with lubrication
  // With lubrication the list is split at every rebuild (from the reference positions): `near`
  // entries (surface gap < skin: may touch before the next rebuild) get the contact kernel,
  // `far` entries (lubrication only) a lean kernel without contact or history. CSR rows of
  // indices into the list.
  std::vector<std::uint32_t> near_offset, near_entry, far_offset, far_entry;
  // The near entries' read-only pair data packed in near order (k = position in near_entry),
  // so that the every-step contact kernel streams ~1/5 of the lubricated list's constants
  // instead of striding through all of it (the histories stay in the list, indexed by entry).
  std::vector<std::uint32_t> near_neighbour;
  std::vector<std::uint8_t> near_image;
  std::vector<double> near_kn, near_eta_n;
  std::vector<LubricationPairConstants> near_lub;
  // The near entries' tangential histories in near order (gathered from the list's at every
  // rebuild, written back before the next and by state()): the near kernels read and write them
  // every step, and in list order they would be one cache line per near pair and component.
  std::vector<double> near_hx, near_hy, near_hz;
  bool lubricated_per_row = false;  // set_per_row_lubricated_kernel
  std::vector<double> sweep_force;  // 3 n, exact lubrication: impulse / dt of the last sweep
  // Exact lubrication, held between refreshes (lubrication_sweep): per row the pairs in reach
  // at the refresh packed at the front of the row's slots, each with its list entry and its
  // impulse factors A_n, B_n, A_t, B_t; per grain the packed count. The refresh interval and
  // the steps left use far_k and far_wait (the explicit scheme's far-pair counters).
  std::vector<std::uint32_t> sweep_entry, sweep_count;
  std::vector<double> sweep_factor;
  // Multiple time stepping of the far pairs (explicit lubrication): they are evaluated when
  // far_wait reaches 0 (and after every rebuild), into per-thread buffers reduced into far_held
  // (per grain: lubrication force x, y, z, then torque x, y, z), which every evaluation adds to
  // the forces. The interval far_k = min(far_interval, 0.1 / (dt x S_far)), S_far the largest
  // per-grain sum of the far pairs' damping rates: a held damping force lags the velocities by
  // < far_k dt, in which that damping alone changes a grain's velocity by < 10 %.
  std::vector<double> far_held;
  long far_wait = 0, far_k = 1;
  bool far_now = true;
  // Held far-pair geometry (explicit lubrication, Lubrication::far_geometry_accuracy > 0): per
  // far slot (far_entry order) c_n, c_t, n_x, n_y, n_z, a_i, a_j, refreshed at a far evaluation
  // when geo_wait has run out (and after every rebuild, step change or restart point); the
  // far evaluations in between recompute the forces from them with the current velocities.
  // Per grain the far pairs' summed damping rate of the refresh (far_sf); the largest far
  // pair's c/m and its grain (held_far_rate, _i: checked every step as at the refresh). geo_k:
  // steps held, accuracy / (max(|v_n|/max(gap, gap_min), |v_ij|/dist) x dt), at most 50 (simulation.cc).
  std::vector<double> far_geo, far_sf;
  double held_far_rate = 0;
  std::size_t held_far_rate_i = 0;
  long geo_wait = 0, geo_k = 1;
  bool geo_now = true;    // this force evaluation refreshes the far geometry (or it is not held)
  bool geo_hold = false;  // the far geometry is held between evaluations (accuracy > 0, explicit)
  double grain_rate = 0;  // 1/s, largest per-grain sum of lubrication damping rates (last far call)
  std::size_t grain_rate_i = 0;

  // Per-thread force buffers: 9 arrays (f, torque, lubrication force) of n each, with explicit
  // lubrication 6 more (far-pair force and torque); thread 0 writes f and torque directly into
  // the particle arrays.
  // n_threads partitions (fixed at allocate_buffers), run by active_threads threads (chosen per
  // step by the governor, or fixed by set_active_threads: forced_threads > 0).
  int n_threads = 1;
  int active_threads = 1;
  int forced_threads = 0;
  ThreadGovernor governor;
  std::vector<std::vector<double>> buffers;
  struct OverlapFlag
  {
    double ratio = 0;
    std::size_t i = 0;
    double lub_rate = 0;  // 1/s, largest c / m of a lubricated pair (explicit scheme)
    std::size_t lub_i = 0;
    double gap_rate = 0;  // 1/s, largest max(|v_n| / max(gap, gap_min), |v_ij| / dist) of a far pair (geometry refresh)
    double far_lub_rate = 0;  // 1/s, largest c / m of a far pair (geometry refresh)
    std::size_t far_lub_i = 0;
  };
  std::vector<OverlapFlag> overlap_flags;  // per thread
  void (Simulation::*pair_kernel)() = nullptr;
  void (Simulation::*sweep_kernel)() = nullptr;  // exact lubrication only
  void (Simulation::*body_kernel)() = nullptr;
};

}  // namespace viscol::dem
