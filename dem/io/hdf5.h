#pragma once
// Checkpoint and restart in HDF5 (OpenMPI build, serial use). The file holds the full dynamic
// state: particles (positions, velocities, forces of the last evaluation, masses, groups, ids),
// the neighbour list with its contact history and periodic images, flat-wall histories and
// positions, rigid-group velocities and forces, time, step and time step. Every dataset carries a
// "unit" attribute.
//
// Restart: build the same scene (settings, particles in the same order, groups, walls) without
// initialising it, then read_checkpoint(): the run continues bit for bit as the uninterrupted one
// with the same thread count (the forces are restored, not recomputed, so no history is advanced).

#include "dem/simulation.h"

#include <string>

namespace viscol::dem
{
void write_checkpoint(Simulation& sim, const std::string& path);
/// Throws std::runtime_error when the file does not match the scene (counts of grains, groups,
/// walls) or cannot be read.
void read_checkpoint(Simulation& sim, const std::string& path);

}  // namespace viscol::dem
