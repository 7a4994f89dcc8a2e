#include "coupling/calibration/points.h"

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "coupling/common/parameters.h"
#include "coupling/common/temporary_file.h"

namespace viscol::calibration
{
namespace
{
struct ControlColumn
{
  const char* name;
  const char* unit;
  double CalibrationPoint::*member;
};
struct MeasuredColumn
{
  const char* name;
  const char* unit;
  Measured CalibrationPoint::*member;
};

const std::array<ControlColumn, 3> controls = {{{"sigma", "Pa", &CalibrationPoint::sigma},
                                                {"U_w", "m/s", &CalibrationPoint::U_w},
                                                {"eta_f", "Pa s", &CalibrationPoint::eta_f}}};
const std::array<MeasuredColumn, 15> measured = {{{"I_c", "1", &CalibrationPoint::I_c},
                                                  {"I_v", "1", &CalibrationPoint::I_v},
                                                  {"mu_eff", "1", &CalibrationPoint::mu_eff},
                                                  {"phi_s", "1", &CalibrationPoint::phi_s},
                                                  {"St", "1", &CalibrationPoint::St},
                                                  {"G", "1", &CalibrationPoint::G},
                                                  {"A", "1", &CalibrationPoint::A},
                                                  {"tau_c", "Pa", &CalibrationPoint::tau_c},
                                                  {"tau_v", "Pa", &CalibrationPoint::tau_v},
                                                  {"Z_c", "1", &CalibrationPoint::Z_c},
                                                  {"phi_NR", "1", &CalibrationPoint::phi_NR},
                                                  {"T_g", "Pa", &CalibrationPoint::T_g},
                                                  {"tau", "Pa", &CalibrationPoint::tau},
                                                  {"sigma_wall", "Pa", &CalibrationPoint::sigma_wall},
                                                  {"shear_rate", "1/s", &CalibrationPoint::shear_rate}}};
const std::array<ControlColumn, 3> run_columns = {{{"steady", "1", &CalibrationPoint::steady},
                                                   {"strain", "1", &CalibrationPoint::strain},
                                                   {"wall_time", "s", &CalibrationPoint::wall_time}}};

std::string format(double v)
{
  if (!std::isfinite(v))
    return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string trim(const std::string& s)
{
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos)
    return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line)
{
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ','))
    cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',')
    cells.emplace_back();
  return cells;
}

// Where a CSV column goes: a control, a measured value or its standard error.
struct Target
{
  double CalibrationPoint::*control = nullptr;
  Measured CalibrationPoint::*meas = nullptr;
  bool is_se = false;
};

} // namespace

std::string csv_header()
{
  std::string h;
  for (const ControlColumn& c : controls)
    h += std::string(c.name) + "[" + c.unit + "],";
  for (const MeasuredColumn& m : measured)
    h += std::string(m.name) + "[" + m.unit + "]," + m.name + "_se[" + m.unit + "],";
  for (const ControlColumn& c : run_columns)
    h += std::string(c.name) + "[" + c.unit + "],";
  h.pop_back();
  return h;
}

std::string to_csv(const std::vector<CalibrationPoint>& points)
{
  std::string out = csv_header() + "\n";
  for (const CalibrationPoint& p : points)
  {
    for (const ControlColumn& c : controls)
      out += format(p.*(c.member)) + ",";
    for (const MeasuredColumn& m : measured)
      out += format((p.*(m.member)).value) + "," + format((p.*(m.member)).se) + ",";
    for (const ControlColumn& c : run_columns)
      out += format(p.*(c.member)) + ",";
    out.back() = '\n';
  }
  return out;
}

std::vector<PointColumn> to_columns(const std::vector<CalibrationPoint>& points)
{
  std::vector<PointColumn> cols;
  const auto add = [&](const char* name, const char* unit, auto get) {
    PointColumn c{name, unit, {}};
    for (const CalibrationPoint& p : points)
      c.values.push_back(get(p));
    cols.push_back(std::move(c));
  };
  for (const ControlColumn& c : controls)
    add(c.name, c.unit, [&](const CalibrationPoint& p) { return p.*(c.member); });
  for (const MeasuredColumn& m : measured)
  {
    add(m.name, m.unit, [&](const CalibrationPoint& p) { return (p.*(m.member)).value; });
    add((std::string(m.name) + "_se").c_str(), m.unit,
        [&](const CalibrationPoint& p) { return (p.*(m.member)).se; });
  }
  for (const ControlColumn& c : run_columns)
    add(c.name, c.unit, [&](const CalibrationPoint& p) { return p.*(c.member); });
  return cols;
}

void write_csv(const std::string& path, const std::vector<CalibrationPoint>& points)
{
  const std::string tmp = temporary_name_beside(path);
  {
    std::ofstream f(tmp);
    if (!f)
      throw std::runtime_error("cannot write " + tmp);
    f << to_csv(points);
    if (!f)
      throw std::runtime_error("failed writing " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

std::vector<CalibrationPoint> from_csv(const std::string& text, const std::string& name)
{
  std::stringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  std::vector<Target> columns;
  bool have_header = false;
  std::vector<CalibrationPoint> points;
  while (std::getline(in, line))
  {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#')
      continue;
    const std::vector<std::string> cells = split(t);
    const std::string where = name + ":" + std::to_string(line_no);
    if (!have_header)
    {
      have_header = true;
      for (const std::string& cell : cells)
      {
        const auto open = cell.find('[');
        const std::string key = trim(cell.substr(0, open));
        std::string unit;
        if (open != std::string::npos)
        {
          const auto close = cell.find(']', open);
          if (close == std::string::npos)
            throw InputError(where + ": column '" + cell + "': unclosed '[' in the unit");
          unit = trim(cell.substr(open + 1, close - open - 1));
        }
        Target target;
        const char* expected = nullptr;
        for (const ControlColumn& c : controls)
          if (key == c.name)
            target.control = c.member, expected = c.unit;
        for (const ControlColumn& c : run_columns)
          if (key == c.name)
            target.control = c.member, expected = c.unit;
        for (const MeasuredColumn& m : measured)
          if (key == m.name || key == std::string(m.name) + "_se")
            target.meas = m.member, target.is_se = key != m.name, expected = m.unit;
        if (expected && unit != expected && !(unit.empty() && std::string(expected) == "1"))
          throw InputError(where + ": column '" + key + "' has unit [" + unit + "], expected [" +
                           expected + "]");
        columns.push_back(target); // unknown columns: both pointers null, ignored
      }
      continue;
    }
    if (cells.size() != columns.size())
      throw InputError(where + ": " + std::to_string(cells.size()) + " cells, header has " +
                       std::to_string(columns.size()));
    CalibrationPoint p;
    for (std::size_t c = 0; c < cells.size(); ++c)
    {
      double v = missing;
      const std::string& s = cells[c];
      if (!s.empty() && s != "nan" && s != "NaN")
      {
        std::size_t used = 0;
        try
        {
          v = std::stod(s, &used);
        }
        catch (const std::exception&)
        {
          used = 0;
        }
        if (used != s.size())
          throw InputError(where + ": column " + std::to_string(c + 1) + ": '" + s +
                           "' is not a number");
      }
      const Target& target = columns[c];
      if (target.control)
        p.*(target.control) = v;
      else if (target.meas)
        (target.is_se ? (p.*(target.meas)).se : (p.*(target.meas)).value) = v;
    }
    points.push_back(p);
  }
  return points;
}

std::vector<CalibrationPoint> read_csv(const std::string& path)
{
  std::ifstream f(path);
  if (!f)
    throw InputError("cannot read calibration points '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  return from_csv(ss.str(), path);
}

double normal_stress_error(const CalibrationPoint& p)
{
  if (!std::isfinite(p.sigma) || !(p.sigma > 0) || !p.sigma_wall.has())
    return missing;
  return std::abs(p.sigma_wall.value / p.sigma - 1);
}

} // namespace viscol::calibration
