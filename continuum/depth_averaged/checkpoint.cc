#include "continuum/depth_averaged/checkpoint.h"

#include "coupling/common/checksum.h"
#include "coupling/common/parameters.h"
#include "coupling/common/temporary_file.h"

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace viscol::depth_averaged
{
namespace
{
namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr const char* format_tag = "viscol.depth_averaged.checkpoint/1";
// The file is prefix + 16 hex digits + middle + state + suffix.
constexpr const char* prefix = "{\"checksum\":\"";
constexpr const char* middle = "\",\"state\":";
constexpr const char* suffix = "}\n";
constexpr std::size_t hex_digits = 16;

std::string hex(std::uint64_t v)
{
  char b[hex_digits + 1];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

Json history_to_json(const std::vector<SurfaceProfile>& history)
{
  // The sample positions change only when the mesh does: each distinct x array once.
  Json xs = Json::array(), profiles = Json::array();
  const std::vector<double>* last = nullptr;
  for (const SurfaceProfile& p : history)
  {
    if (!last || *last != p.x)
    {
      xs.push_back(p.x);
      last = &p.x;
    }
    profiles.push_back({{"time", p.time}, {"x", xs.size() - 1}, {"h", p.h}});
  }
  return {{"x", xs}, {"profiles", profiles}};
}

/// Whether every number in `j` is finite (JSON has no inf/nan, but 1e400 parses as inf).
bool all_finite(const Json& j)
{
  if (j.is_number_float())
    return std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const Json& v : j)
      if (!all_finite(v))
        return false;
  return true;
}

std::vector<SurfaceProfile> history_from_json(const Json& j)
{
  const auto xs = j.at("x").get<std::vector<std::vector<double>>>();
  std::vector<SurfaceProfile> history;
  for (const Json& p : j.at("profiles"))
  {
    SurfaceProfile s;
    s.time = p.at("time").get<double>();
    s.x = xs.at(p.at("x").get<std::size_t>());
    s.h = p.at("h").get<std::vector<double>>();
    if (s.x.size() != s.h.size() || s.x.size() < 2 || !std::isfinite(s.time))
      throw std::runtime_error("profile");
    history.push_back(std::move(s));
  }
  return history;
}
}  // namespace

std::uintmax_t write_checkpoint(const CheckpointControl& control, const Solver::State& solver,
                                const CollapseRun& run, const LoopState& loop)
{
  Json s;
  s["format"] = format_tag;
  s["fingerprint"] = control.fingerprint;
  s["solver"] = {{"time", solver.t},         {"steps", solver.steps},
                 {"retries", solver.retries}, {"outflow_mass", solver.outflow_mass},
                 {"clipped", solver.clipped}, {"centres", solver.centres},
                 {"levels", solver.levels},   {"h", solver.h},
                 {"q", solver.q}};
  Json vtu = Json::array();
  for (const auto& [t, name] : loop.vtu_records)
    vtu.push_back({{"time", t}, {"file", name}});
  s["loop"] = {{"next_profile", loop.next_profile}, {"next_vtu", loop.next_vtu},
               {"slow_since", loop.slow_since},     {"m0", loop.m0},
               {"wall_seconds", loop.wall_before},  {"vtu_files", vtu}};
  s["history"] = history_to_json(run.history);
  s["range"] = rheology::tally_state(run.range);
  s["range_wall_seconds"] = run.range_wall_time;
  const std::string state = s.dump();  // shortest round-trip doubles
  const std::string tmp = temporary_name_beside(control.path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << prefix << hex(fnv1a(state.data(), state.size())) << middle << state << suffix;
    out.close();
    if (!out)
    {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("depth-averaged collapse: could not write the checkpoint " + tmp);
    }
  }
  fs::rename(tmp, control.path);  // atomic: the previous checkpoint stays until this one is whole
  std::error_code ec;
  return fs::file_size(control.path, ec);
}

void read_checkpoint(const CheckpointControl& control, Solver::State& solver, CollapseRun& run,
                     LoopState& loop)
{
  const std::string& file = control.path;
  if (!fs::exists(file))
    throw InputError("checkpoint/restart: no checkpoint " + file +
                     " (run without checkpoint/restart to start afresh)");
  std::string text;
  {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream o;
    o << in.rdbuf();
    text = o.str();
  }
  const std::string p = prefix, m = middle, e = suffix;
  const std::size_t head = p.size() + hex_digits + m.size();
  if (text.size() < head + e.size() || text.compare(0, p.size(), p) != 0 ||
      text.compare(p.size() + hex_digits, m.size(), m) != 0 ||
      text.compare(text.size() - e.size(), e.size(), e) != 0)
    throw InputError("checkpoint/restart: " + file +
                     " is not a usable checkpoint (not a depth-averaged checkpoint file)");
  const std::string state = text.substr(head, text.size() - head - e.size());
  if (text.substr(p.size(), hex_digits) != hex(fnv1a(state.data(), state.size())))
    throw InputError("checkpoint/restart: " + file +
                     " is not a usable checkpoint (damaged: checksum)");
  try
  {
    const Json s = Json::parse(state);
    if (!all_finite(s))
      throw std::runtime_error("a number out of range");
    if (s.at("format").get<std::string>() != format_tag)
      throw InputError("checkpoint/restart: " + file + " is of another format (" +
                       s.at("format").get<std::string>() + ")");
    const std::string diff =
        fingerprint_difference(s.at("fingerprint").get<std::string>(), control.fingerprint);
    if (!diff.empty())
      throw InputError("checkpoint/restart: " + file + " was written with other parameters (" +
                       diff + ")");
    const Json& v = s.at("solver");
    solver.t = v.at("time").get<double>();
    solver.steps = v.at("steps").get<long>();
    solver.retries = v.at("retries").get<long>();
    solver.outflow_mass = v.at("outflow_mass").get<double>();
    solver.clipped = v.at("clipped").get<double>();
    solver.centres = v.at("centres").get<std::vector<double>>();
    solver.levels = v.at("levels").get<std::vector<int>>();
    solver.h = v.at("h").get<std::vector<double>>();
    solver.q = v.at("q").get<std::vector<double>>();
    const Json& l = s.at("loop");
    loop.next_profile = l.at("next_profile").get<double>();
    loop.next_vtu = l.at("next_vtu").get<double>();
    loop.slow_since = l.at("slow_since").get<double>();
    loop.m0 = l.at("m0").get<double>();
    loop.wall_before = l.at("wall_seconds").get<double>();
    loop.vtu_records.clear();
    for (const Json& r : l.at("vtu_files"))
      loop.vtu_records.emplace_back(r.at("time").get<double>(), r.at("file").get<std::string>());
    run.history = history_from_json(s.at("history"));
    rheology::restore_tally_state(s.at("range"), run.range);
    run.range_wall_time = s.at("range_wall_seconds").get<double>();
    if (run.history.empty() || !(loop.m0 > 0) || !(loop.wall_before >= 0))
      throw std::runtime_error("inconsistent");
  }
  catch (const InputError&)
  {
    throw;
  }
  catch (const std::exception&)
  {
    throw InputError("checkpoint/restart: " + file + " is not a usable checkpoint (damaged)");
  }
}

}  // namespace viscol::depth_averaged
