// SVG plots through gnuplot; the data and the .gp script stay beside each plot for restyling.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace concord {

struct PlotSpec {
  std::string name;  // files name.dat, name.gp, name.svg
  std::string title, xlabel = "t [s]", ylabel;
  std::vector<std::string> series;             // one title per y column
  std::vector<double> x;                       // shared abscissa
  std::vector<std::vector<double>> y;          // y[s][k]
  struct Shade {
    double from = 0.0, to = 0.0;
    std::string label;  // drawn at the top of the interval
  };
  std::vector<Shade> shaded;  // x intervals to shade (fault windows); overlaps show darker
  bool logy = false;
};

// Throws std::runtime_error when gnuplot is missing or fails.
void WritePlot(const std::filesystem::path& dir, const PlotSpec& spec);
bool GnuplotAvailable();
// Runs `gnuplot script` in dir (any characters in the path); throws with gnuplot's messages.
void RunGnuplot(const std::filesystem::path& dir, const std::string& script);

}  // namespace concord
