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

// Throws IoError (exit 1) naming the file when a file cannot be written or gnuplot fails.
void WritePlot(const std::filesystem::path& dir, const PlotSpec& spec);
bool GnuplotAvailable();
// Runs `gnuplot script` in dir (any characters in the path); script NAME.gp writes NAME.svg.
// IoError naming NAME.svg when gnuplot fails (with its messages) or leaves the SVG incomplete (a
// full disk, a file size limit: gnuplot itself does not notice), with the OS's reason.
void RunGnuplot(const std::filesystem::path& dir, const std::string& script);

}  // namespace concord
