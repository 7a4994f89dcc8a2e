#include "coupling/common/parameters.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <algorithm>
#include <map>
#include <sstream>

namespace viscol
{
namespace
{
std::string format_number(double v)
{
  std::ostringstream s;
  s << std::setprecision(12) << v;
  return s.str();
}

std::string trim(const std::string& s)
{
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos)
    return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_path(const std::string& path)
{
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(path);
  while (std::getline(in, part, '/'))
    parts.push_back(part);
  return parts;
}

std::unique_ptr<dealii::Patterns::PatternBase> to_dealii(const Pattern& p)
{
  using namespace dealii::Patterns;
  switch (p.kind)
  {
    case Pattern::Kind::real:
      return std::make_unique<Double>(p.lower, p.upper);
    case Pattern::Kind::integer:
      return std::make_unique<Integer>(static_cast<int>(p.lower), static_cast<int>(p.upper));
    case Pattern::Kind::boolean:
      return std::make_unique<Bool>();
    case Pattern::Kind::choice:
    {
      std::string list;
      for (const auto& c : p.choices)
        list += (list.empty() ? "" : "|") + c;
      return std::make_unique<Selection>(list);
    }
    case Pattern::Kind::text:
      break;
  }
  return std::make_unique<Anything>();
}


// strtod-based strict number check: the whole string must be one finite decimal number (strtod
// alone also reads hexadecimal floats such as "0x.12", which deal.II's Double pattern rejects).
bool parse_real(const std::string& s, double& v)
{
  const std::string t = trim(s);
  if (t.empty() || t.find_first_not_of("0123456789+-.eE") != std::string::npos)
    return false;
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(v);
}
}  // namespace

// User text as it may appear in a one-line message: control characters escaped, long text cut.
std::string printable(const std::string& s)
{
  std::string out;
  for (unsigned char c : s.substr(0, 80))
  {
    if (c < 0x20 || c == 0x7f)
    {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
    else
      out += static_cast<char>(c);
  }
  return s.size() > 80 ? out + "..." : out;
}

Pattern Pattern::real(double lower, double upper)
{
  Pattern p;
  p.kind = Kind::real;
  p.lower = lower;
  p.upper = upper;
  return p;
}
Pattern Pattern::integer(long lower, long upper)
{
  Pattern p;
  p.kind = Kind::integer;
  p.lower = static_cast<double>(lower);
  p.upper = static_cast<double>(upper);
  return p;
}
Pattern Pattern::boolean()
{
  Pattern p;
  p.kind = Kind::boolean;
  return p;
}
Pattern Pattern::choice(std::vector<std::string> options)
{
  Pattern p;
  p.kind = Kind::choice;
  p.choices = std::move(options);
  return p;
}
Pattern Pattern::text() { return Pattern(); }

std::string Pattern::describe() const
{
  switch (kind)
  {
    case Kind::real:
      return "a real number in [" + format_number(lower) + ", " + format_number(upper) + "]";
    case Kind::integer:
      return "an integer in [" + format_number(lower) + ", " + format_number(upper) + "]";
    case Kind::boolean:
      return "true or false";
    case Kind::choice:
    {
      std::string list;
      for (const auto& c : choices)
        list += (list.empty() ? "" : " | ") + c;
      return "one of: " + list;
    }
    case Kind::text:
      break;
  }
  return "any text";
}

struct Parameters::Impl
{
  struct Entry
  {
    std::string default_value;
    Pattern pattern;
    std::string unit;
    std::string doc;
  };
  dealii::ParameterHandler prm;
  std::vector<std::string> order;
  std::map<std::string, Entry> entries;
  std::vector<std::function<void(const Parameters&)>> checks;

  const Entry& entry(const std::string& path) const
  {
    const auto it = entries.find(path);
    if (it == entries.end())
      throw InputError(printable(path) + ": unknown parameter" + suggestion(path));
    return it->second;
  }

  std::string suggestion(const std::string& path) const
  {
    const auto parts = split_path(path);
    std::string section = path.substr(0, path.rfind('/') == std::string::npos ? 0 : path.rfind('/'));
    std::string known;
    for (const auto& p : order)
      if (!section.empty() && p.compare(0, section.size() + 1, section + "/") == 0)
        known += (known.empty() ? "" : ", ") + p.substr(section.size() + 1);
    if (!known.empty())
      return " (keys in " + section + ": " + known + ")";
    std::string sections;
    std::string last;
    for (const auto& p : order)
    {
      const std::string s = p.substr(0, p.find('/'));
      if (s != last && sections.find(s + ",") == std::string::npos)
        sections += s + ", ";
      last = s;
    }
    if (!sections.empty())
      sections.resize(sections.size() - 2);
    return " (sections: " + sections + "; see --print-parameters)";
  }

  // Runs `f` inside the nested deal.II subsections of `path`, with the last component as key.
  template <typename F>
  auto in_section(const std::string& path, F&& f) const
  {
    auto& handler = const_cast<dealii::ParameterHandler&>(prm);
    const auto parts = split_path(path);
    for (std::size_t i = 0; i + 1 < parts.size(); ++i)
      handler.enter_subsection(parts[i]);
    struct Leave
    {
      dealii::ParameterHandler& h;
      std::size_t n;
      ~Leave()
      {
        for (std::size_t i = 0; i < n; ++i)
          h.leave_subsection();
      }
    } leave{handler, parts.size() - 1};
    return f(handler, parts.back());
  }
};

Parameters::Parameters() : impl(std::make_unique<Impl>()) {}
Parameters::~Parameters() = default;
Parameters::Parameters(Parameters&&) noexcept = default;
Parameters& Parameters::operator=(Parameters&&) noexcept = default;

void Parameters::declare(const std::string& path, const std::string& default_value,
                         const Pattern& pattern, const std::string& unit, const std::string& doc)
{
  if (impl->entries.count(path))
    throw std::logic_error("parameter declared twice: " + path);
  if (path.find('/') == std::string::npos)
    throw std::logic_error("parameter path needs a section: " + path);
  const auto dp = to_dealii(pattern);
  if (!dp->match(default_value))
    throw std::logic_error("default of " + path + " does not match its pattern");
  impl->in_section(path, [&](dealii::ParameterHandler& h, const std::string& key) {
    h.declare_entry(key, default_value, *dp, doc);
    return 0;
  });
  impl->order.push_back(path);
  impl->entries[path] = Impl::Entry{default_value, pattern, unit, doc};
}

void Parameters::set_default(const std::string& path, const std::string& default_value)
{
  if (!impl->entries.count(path))
    throw std::logic_error("set_default of an undeclared parameter: " + path);
  auto& e = impl->entries[path];
  if (!to_dealii(e.pattern)->match(default_value))
    throw std::logic_error("new default of " + path + " does not match its pattern");
  set(path, default_value, "");
  e.default_value = default_value;
}

void Parameters::add_check(std::function<void(const Parameters&)> check)
{
  impl->checks.push_back(std::move(check));
}

void Parameters::set(const std::string& path, const std::string& raw, const std::string& origin)
{
  const auto& e = impl->entry(path);
  const std::string value = trim(raw);
  const std::string where = origin.empty() ? "" : " (" + origin + ")";
  const auto fail = [&](const std::string& why) {
    throw InputError(path + " = '" + printable(value) + "'" + where + ": " + why + "; allowed: " +
                     e.pattern.describe() + (e.unit.empty() ? "" : " [" + e.unit + "]"));
  };
  double v = 0;
  switch (e.pattern.kind)
  {
    case Pattern::Kind::real:
      if (!parse_real(value, v))
        fail("not a number");
      if (v < e.pattern.lower || v > e.pattern.upper)
        fail("out of range");
      break;
    case Pattern::Kind::integer:
      if (!parse_real(value, v) || v != std::floor(v) || value.find_first_of(".eE") != std::string::npos)
        fail("not an integer");
      if (v < e.pattern.lower || v > e.pattern.upper)
        fail("out of range");
      break;
    case Pattern::Kind::boolean:
    case Pattern::Kind::choice:
      if (!to_dealii(e.pattern)->match(value))
        fail("not allowed");
      break;
    case Pattern::Kind::text:
      break;
  }
  impl->in_section(path, [&](dealii::ParameterHandler& h, const std::string& key) {
    h.set(key, value);
    return 0;
  });
}

void Parameters::set_assignment(const std::string& assignment)
{
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set '" + printable(assignment) + "': expected section/key=value");
  set(trim(assignment.substr(0, eq)), assignment.substr(eq + 1), "--set");
}

void Parameters::parse_prm(const std::string& text, const std::string& origin)
{
  std::istringstream in(text);
  std::vector<std::string> sections;
  std::string line, pending;
  int number = 0, first_line = 0;
  while (std::getline(in, line))
  {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos)
      line.erase(hash);
    line = trim(line);
    if (!pending.empty() || (!line.empty() && line.back() == '\\'))
    {
      if (pending.empty())
        first_line = number;
      if (!line.empty() && line.back() == '\\')
      {
        pending += line.substr(0, line.size() - 1) + " ";
        continue;
      }
      line = pending + line;
      pending.clear();
    }
    else
      first_line = number;
    if (line.empty())
      continue;
    const std::string where = origin + ":" + std::to_string(first_line);
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "subsection")
    {
      const std::string name = trim(line.substr(10));
      if (name.empty())
        throw InputError(where + ": 'subsection' needs a name");
      sections.push_back(name);
    }
    else if (word == "end")
    {
      if (sections.empty())
        throw InputError(where + ": 'end' without an open subsection");
      sections.pop_back();
    }
    else if (word == "set")
    {
      const auto eq = line.find('=');
      if (eq == std::string::npos)
        throw InputError(where + ": expected 'set key = value'");
      std::string path;
      for (const auto& s : sections)
        path += s + "/";
      path += trim(line.substr(3, eq - 3));
      if (!impl->entries.count(path))
        throw InputError(where + ": " + printable(path) + ": unknown parameter" +
                         impl->suggestion(path));
      set(path, line.substr(eq + 1), where);
    }
    else
      throw InputError(where + ": expected 'subsection', 'set' or 'end', found '" +
                       printable(word) + "'");
  }
  if (!sections.empty())
    throw InputError(origin + ": subsection '" + printable(sections.back()) +
                     "' is not closed with 'end'");
}

void Parameters::parse_json(const std::string& text, const std::string& origin)
{
  nlohmann::json j;
  try
  {
    j = nlohmann::json::parse(text);
  }
  catch (const nlohmann::json::exception& e)
  {
    std::string what = e.what();
    throw InputError(origin + ": not valid JSON (" + printable(what.substr(what.find(']') + 2)) + ")");
  }
  std::function<void(const nlohmann::json&, const std::string&)> walk =
      [&](const nlohmann::json& node, const std::string& prefix) {
        if (!node.is_object())
          throw InputError(origin + ": " + (prefix.empty() ? "top level" : printable(prefix)) +
                           ": expected an object of sections");
        for (const auto& [key, value] : node.items())
        {
          const std::string path = prefix.empty() ? key : prefix + "/" + key;
          if (prefix.empty() && key == "units")
            continue;  // written by to_json() for the reader's benefit
          if (value.is_object())
            walk(value, path);
          else if (!impl->entries.count(path))
            throw InputError(origin + ": " + printable(path) + ": unknown parameter" +
                             impl->suggestion(path));
          else if (value.is_string())
            set(path, value.get<std::string>(), origin);
          else if (value.is_boolean() || value.is_number())
            set(path, value.is_number_float() ? format_number(value.get<double>()) : value.dump(),
                origin);
          else
            throw InputError(origin + ": " + printable(path) +
                             ": expected a number, string or boolean");
        }
      };
  walk(j, "");
}

void Parameters::parse_file(const std::string& filename)
{
  std::ifstream in(filename);
  if (!in)
    throw InputError(filename + ": cannot open parameter file");
  std::stringstream text;
  text << in.rdbuf();
  const bool json = filename.size() > 5 && filename.substr(filename.size() - 5) == ".json";
  if (json)
    parse_json(text.str(), filename);
  else
    parse_prm(text.str(), filename);
}

void Parameters::check() const
{
  for (const auto& c : impl->checks)
    c(*this);
}

bool Parameters::has(const std::string& path) const { return impl->entries.count(path) > 0; }

std::string Parameters::get(const std::string& path) const
{
  impl->entry(path);
  return impl->in_section(path, [](dealii::ParameterHandler& h, const std::string& key) {
    return h.get(key);
  });
}

double Parameters::get_double(const std::string& path) const
{
  double v = 0;
  parse_real(get(path), v);
  return v;
}

long Parameters::get_integer(const std::string& path) const
{
  return static_cast<long>(get_double(path));
}

bool Parameters::get_bool(const std::string& path) const
{
  const std::string v = get(path);
  return v == "true" || v == "yes";
}

const Pattern& Parameters::pattern(const std::string& path) const { return impl->entry(path).pattern; }
const std::string& Parameters::unit(const std::string& path) const { return impl->entry(path).unit; }
std::vector<std::string> Parameters::paths() const { return impl->order; }

void Parameters::print(std::ostream& out, const std::string& header) const
{
  if (!header.empty())
  {
    std::istringstream h(header);
    std::string line;
    while (std::getline(h, line))
      out << "# " << line << "\n";
    out << "\n";
  }
  // Group by full section path in declaration order of first appearance.
  std::vector<std::string> sections;
  std::map<std::string, std::vector<std::string>> by_section;
  for (const auto& p : impl->order)
  {
    const std::string s = p.substr(0, p.rfind('/'));
    if (!by_section.count(s))
      sections.push_back(s);
    by_section[s].push_back(p);
  }
  for (const auto& s : sections)
  {
    const auto parts = split_path(s);
    std::string indent;
    for (const auto& part : parts)
    {
      out << indent << "subsection " << part << "\n";
      indent += "  ";
    }
    for (const auto& p : by_section[s])
    {
      const auto& e = impl->entries.at(p);
      out << indent << "# " << e.doc << "\n";
      out << indent << "# unit: " << (e.unit.empty() ? "-" : e.unit) << "; allowed: "
          << e.pattern.describe() << "; default: " << e.default_value << "\n";
      out << indent << "set " << p.substr(p.rfind('/') + 1) << " = " << get(p) << "\n";
    }
    for (std::size_t i = parts.size(); i-- > 0;)
      out << std::string(2 * i, ' ') << "end\n";
    out << "\n";
  }
}

std::string Parameters::to_json() const
{
  nlohmann::ordered_json j, units;
  for (const auto& p : impl->order)
  {
    const auto parts = split_path(p);
    nlohmann::ordered_json* node = &j;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i)
      node = &(*node)[parts[i]];
    const auto& e = impl->entries.at(p);
    const std::string v = get(p);
    switch (e.pattern.kind)
    {
      case Pattern::Kind::real:
        (*node)[parts.back()] = get_double(p);
        break;
      case Pattern::Kind::integer:
        (*node)[parts.back()] = get_integer(p);
        break;
      case Pattern::Kind::boolean:
        (*node)[parts.back()] = get_bool(p);
        break;
      default:
        (*node)[parts.back()] = v;
    }
    if (!e.unit.empty())
      units[p] = e.unit;
  }
  j["units"] = units;
  return j.dump(2);
}

const std::vector<std::string>& run_time_only_parameters()
{
  static const std::vector<std::string> paths = {"dem/adaptive_threads"};
  return paths;
}

bool is_run_time_only(const std::string& path)
{
  const auto& r = run_time_only_parameters();
  return std::find(r.begin(), r.end(), path) != r.end();
}

std::string parameter_fingerprint(const Parameters& prm, const std::vector<std::string>& excluded)
{
  std::string f;
  for (const auto& path : prm.paths())
  {
    bool skip = is_run_time_only(path);
    for (const auto& e : excluded)
      skip = skip || path.rfind(e, 0) == 0;
    if (!skip)
      f += path + "=" + prm.get(path) + "\n";
  }
  return f;
}

/// See parameters.h.
std::string fingerprint_difference(const std::string& there, const std::string& here,
                                   const std::vector<std::string>& may_differ)
{
  // Parameters added after checkpoints were first written, with the value that reproduces what
  // the program did before they existed: an older checkpoint lacks them and matches that value.
  static const std::map<std::string, std::string> added_later = {
      {"dem/lubrication_far_geometry_accuracy", "0"},
      {"shear_cell/ramp_strain", "0"},
      {"shear_cell/ramp_coefficient", "0"},
      {"dem_collapse/seeds", "1"},
  };
  const auto skipped = [&](const std::string& key) {
    for (const auto& m : may_differ)
      if (key.rfind(m, 0) == 0)
        return true;
    return false;
  };
  // key -> value, and the keys of `here` in their order.
  const auto parse = [&](const std::string& f, std::vector<std::string>* order) {
    std::map<std::string, std::string> m;
    std::istringstream in(f);
    std::string line;
    while (std::getline(in, line))
    {
      const auto e = line.find('=');
      const std::string key = line.substr(0, e);
      if (skipped(key))
        continue;
      m[key] = e == std::string::npos ? std::string() : line.substr(e + 1);
      if (order)
        order->push_back(key);
    }
    return m;
  };
  std::vector<std::string> order;
  const auto a = parse(there, nullptr), b = parse(here, &order);
  for (const auto& key : order)
  {
    const auto it = a.find(key);
    if (it == a.end())
    {
      const auto old = added_later.find(key);
      if (old != added_later.end() && old->second == b.at(key))
        continue;
      return "parameter " + printable(key) + " differs (absent there, '" +
             printable(b.at(key)) + "' here)";
    }
    if (it->second != b.at(key))
      return printable(key) + " = '" + printable(it->second) + "' there, '" +
             printable(b.at(key)) + "' here";
  }
  for (const auto& [key, value] : a)
    if (!b.count(key))
      return "parameter " + printable(key) + " differs ('" + printable(value) +
             "' there, absent here)";
  return "";
}
}  // namespace viscol
