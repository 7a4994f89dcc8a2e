#pragma once
// Checkpoint scene data of the DEM column collapse (docs/checkpoints.md): the prepared column
// (stage "deposited": grains, counts, domain, datum) and, in the collapse stage, the surface
// history, motion samples, rest detector and output counters kept by run_collapse.

#include "dem/io/hdf5.h"
#include "dem/scenes/column_collapse.h"

namespace viscol::dem
{
void save_collapse_scene(const CollapseScene& scene, SceneData& d);
/// InputError when an entry is missing or of the wrong size.
CollapseScene load_collapse_scene(const SceneData& d);

void save_profiles(const std::vector<SurfaceProfile>& profiles, SceneData& d);
std::vector<SurfaceProfile> load_profiles(const SceneData& d);
void save_motion(const std::vector<MotionSample>& motion, SceneData& d);
std::vector<MotionSample> load_motion(const SceneData& d);

}  // namespace viscol::dem
