#pragma once
// Small DEM scenes of the stability map (`viscol bench --target stability`,
// docs/stability.md): each runs a fixed physical duration at dt = ratio x the unit-safety step
// estimate min(t_R, t_H/10[, t_L]) of timestep.h (so the largest stable ratio is the largest
// stable `dem/time_step_safety`) and returns what the core's blow-up detection said and the
// measured quantities, for the step search of coupling/common/step_search.h.
//  * CollisionProbe: a head-on collision of two equal grains at the approach speed
//    `impact_speed`, from a surface gap gap0 (lubricated: gap_min, the edge of the clamped,
//    stiffest part of Eq. 2.2; dry: 0.01 d); measures the rebound ratio e = v_n(T)/v0 and the
//    peak overlap / R.
//  * PackingProbe: a compacted bed (bed.h) agitated with random velocities (rms relative speed
//    about `impact_speed`); measures KE(T)/KE(0) and the mean contact overlap / mean R at T.

#include "coupling/common/step_search.h"
#include "dem/scenes/bed.h"
#include "dem/simulation.h"

#include <vector>

namespace viscol::dem
{
/// The core's estimate at unit safety for grains of radius r_min, density rho.
TimeStepEstimate unit_safety_estimate(const SimulationSettings& s, double r_min, double rho);

class CollisionProbe
{
public:
  /// `s`: contact, lubrication, impact_speed, max_overlap_fraction; domain and dt are set here.
  CollisionProbe(const SimulationSettings& s, double diameter, double rho);
  const TimeStepEstimate& estimate() const { return est; }
  double duration() const { return T; }  // s
  std::vector<StepTolerance> tolerances() const;
  StepSearchSettings search_settings() const;
  StepProbe operator()(double ratio) const;

private:
  SimulationSettings base;
  double R, rho, gap0, T;
  TimeStepEstimate est;
};

/// A compacted bed of about n grains of diameters in [0.9 d, 1.1 d] for the contact model of
/// `s` (prepared with the step of the default safety), 7.9 diameters wide, under 10 g.
Bed stability_bed(const SimulationSettings& s, std::size_t n, double diameter, double rho,
                  BedSpec& spec);

class PackingProbe
{
public:
  PackingProbe(const SimulationSettings& s, const Bed& bed, const BedSpec& spec);
  const TimeStepEstimate& estimate() const { return est; }
  double duration() const { return T; }  // s
  std::vector<StepTolerance> tolerances() const;
  StepSearchSettings search_settings() const;
  StepProbe operator()(double ratio) const;

  /// Lubrication stiffness of the initial bed (no lubrication: infinite times, zero counts).
  struct Damping
  {
    double pair_time = 0;   // s, 1 / max over pairs of c/m_eff (normal and tangential modes)
    double grain_time = 0;  // s, 1 / max over grains of the sum over their lubricated pairs
    double pairs_per_grain = 0;  // lubricated pairs (surface gap < gap_max) per grain
  };
  /// The explicit pair check allows c dt / m_eff <= 2 per pair; a grain's velocity is damped by
  /// the sum over its pairs (Gershgorin: the largest rate is at most twice the largest row sum
  /// of diagonal terms), so the explicit scheme needs about dt < grain_time (see
  /// docs/stability.md).
  Damping lubrication_damping() const;

private:
  SimulationSettings base;
  const Bed& bed;
  BedSpec spec;
  double T, r_mean;
  TimeStepEstimate est;
};

}  // namespace viscol::dem
