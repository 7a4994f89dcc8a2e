#pragma once
// The calibration figures (paper Figs. 4-9, 11, 12, 14) drawn by
// scripts/plots/calibration_plots.py from a points CSV and a fit_all() report.

#include <string>
#include <vector>

namespace viscol::calibration
{
struct PlotResult
{
  bool ok = false;
  std::string message;            // why not ok (no python, no matplotlib, script failed)
  std::vector<std::string> files; // PNGs written
  std::string log;                // the script's output (skipped figures are named there)
};

/// The plot script: $VISCOL_PLOT_SCRIPT, else the source tree's scripts/plots/, else the
/// installed share/viscol/scripts/plots/. Empty if none exists.
std::string find_plot_script();

/// Run the plot script with $VISCOL_PYTHON (default /usr/bin/python3). `figures` selects a
/// subset ("fig04", "fig05", ..., "fig14"; empty: all). `paper_laws` passes --paper-laws: the
/// paper's own curves, at its published coefficients, are drawn beside the fitted laws (the log
/// then has "calibration_plots: paper laws drawn on fig04, ..."). Never throws for a missing
/// interpreter or package: the result says what is missing.
PlotResult make_calibration_plots(const std::string& points_csv, const std::string& report_json,
                                  const std::string& out_dir,
                                  const std::vector<std::string>& figures = {},
                                  bool paper_laws = false);

} // namespace viscol::calibration
