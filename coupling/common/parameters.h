#pragma once
// viscol::Parameters: every user parameter is declared once, with unit, default, bounds and one
// line of documentation. The values live in a deal.II ParameterHandler (see parameters.cc); this
// header is free of deal.II so that dem/ can declare its own parameters without seeing deal.II.
//
// Paths are "section/key" or "section/sub/key" (snake_case). Bad input throws viscol::InputError
// with one line that names the key and what is allowed; apps turn it into exit code 2.

#include <functional>
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace viscol
{
/// Bad user input: unknown key, value out of range, malformed number, missing file. One line.
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// What values a parameter accepts. Built with the factory functions below.
struct Pattern
{
  enum class Kind { real, integer, boolean, choice, text };
  Kind kind = Kind::text;
  double lower = 0, upper = 0;         // real, integer: inclusive bounds
  std::vector<std::string> choices;    // choice
  std::string describe() const;        // "a real number in [1, 1e+06]"

  static Pattern real(double lower, double upper);
  static Pattern integer(long lower, long upper);
  static Pattern boolean();
  static Pattern choice(std::vector<std::string> options);
  static Pattern text();
};

/// User text as it may appear in a one-line message: control characters escaped, long text cut.
std::string printable(const std::string& s);

class Parameters
{
public:
  Parameters();
  ~Parameters();
  Parameters(Parameters&&) noexcept;
  Parameters& operator=(Parameters&&) noexcept;

  /// Declares `path` once. Declaring a path twice is a programming error (std::logic_error).
  void declare(const std::string& path, const std::string& default_value, const Pattern& pattern,
               const std::string& unit, const std::string& doc);
  /// A command that embeds another command's section with other defaults (calibrate's small
  /// shear cells) changes the declared default here, before any input is read; the value must
  /// match the declared pattern (std::logic_error otherwise). The entry stays declared once.
  void set_default(const std::string& path, const std::string& default_value);
  /// A cross-field check, run by check(); it throws InputError("section/key: why").
  void add_check(std::function<void(const Parameters&)> check);

  /// Reads a parameter file: deal.II .prm syntax, or JSON (by the .json ending).
  void parse_file(const std::string& filename);
  /// Parses the .prm text `text`; `origin` names it in error messages.
  void parse_prm(const std::string& text, const std::string& origin);
  void parse_json(const std::string& text, const std::string& origin);
  /// One override, "section/key=value" (the --set option).
  void set_assignment(const std::string& assignment);
  void set(const std::string& path, const std::string& value, const std::string& origin = "--set");
  /// Runs every cross-field check.
  void check() const;

  bool has(const std::string& path) const;
  std::string get(const std::string& path) const;
  double get_double(const std::string& path) const;
  long get_integer(const std::string& path) const;
  bool get_bool(const std::string& path) const;
  const Pattern& pattern(const std::string& path) const;
  const std::string& unit(const std::string& path) const;
  std::vector<std::string> paths() const;  // in declaration order

  /// Writes a parameter file that parse_prm reads back: for every entry its documentation, unit,
  /// allowed values and default as comments, then `set key = value` with the current value.
  void print(std::ostream& out, const std::string& header = "") const;
  /// {"section": {"key": value}} with numbers as numbers, plus a "units" map.
  std::string to_json() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl;
};

/// "path=value\n" for every parameter except those under the `excluded` prefixes: what must
/// match when a run continues from a checkpoint (DEM and continuum alike).
std::string parameter_fingerprint(const Parameters& prm, const std::vector<std::string>& excluded);

/// Settings that change how fast a run goes, never its result (e.g. dem/adaptive_threads): left
/// out of every fingerprint and resume key.
const std::vector<std::string>& run_time_only_parameters();
bool is_run_time_only(const std::string& path);
/// The first parameter (in the order of `here`) in which two fingerprints differ, as "key = 'A'
/// there, 'B' here" or "parameter K differs" (absent on one side), printable; empty when they
/// match. Keys under the `may_differ` prefixes are not compared (keys that only decide when a run
/// stops). A key absent there, i.e. a parameter added after the checkpoint was written, matches
/// when it has here the value that gives the older program's behaviour (a short table in
/// parameters.cc; docs/checkpoints.md).
std::string fingerprint_difference(const std::string& there, const std::string& here,
                                   const std::vector<std::string>& may_differ = {});

}  // namespace viscol
