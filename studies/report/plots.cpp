#include "studies/report/plots.h"

#include <sys/resource.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "studies/common/output_dir.h"

namespace concord {

namespace fs = std::filesystem;

bool GnuplotAvailable() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

namespace {

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// For the shell: a single-quoted word, each ' written as '\'' (gnuplot's '' would not do).
std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Whether some series has a point gnuplot can draw (finite x and y; y > 0 on a log scale).
bool AnyFinitePoint(const PlotSpec& spec) {
  for (const auto& col : spec.y)
    for (std::size_t k = 0; k < spec.x.size() && k < col.size(); ++k)
      if (std::isfinite(spec.x[k]) && std::isfinite(col[k]) && (!spec.logy || col[k] > 0)) return true;
  return false;
}

// Whether file is a whole SVG: its last tag, before trailing white space, is </svg>.
bool EndsAnSvg(const fs::path& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  const std::streamoff n = std::min<std::streamoff>(size, 64);
  std::string tail(static_cast<std::size_t>(n), '\0');
  in.seekg(size - n);
  in.read(tail.data(), n);
  while (!tail.empty() && std::isspace(static_cast<unsigned char>(tail.back()))) tail.pop_back();
  return tail.size() >= 6 && tail.compare(tail.size() - 6, 6, "</svg>") == 0;
}

// The OS's reason when a child's write into file was refused without telling us: the file
// reached the process' file size limit (EFBIG), or its file system is full (ENOSPC). Empty when
// neither holds.
std::string WhyTheDiskRefused(const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  rlimit lim{};
  if (!ec && getrlimit(RLIMIT_FSIZE, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY && size >= lim.rlim_cur)
    return fmt::format("{} (the file size limit, RLIMIT_FSIZE, is {} bytes)", std::strerror(EFBIG), lim.rlim_cur);
  struct statvfs fsinfo {};
  if (statvfs(file.parent_path().c_str(), &fsinfo) == 0 && fsinfo.f_bavail == 0) return std::strerror(ENOSPC);
  return "";
}

}  // namespace

void RunGnuplot(const fs::path& dir, const std::string& script) {
  const fs::path log = dir / (script + ".log");
  const fs::path svg = dir / fs::path(script).replace_extension(".svg");
  const std::string cmd = fmt::format("cd {} && gnuplot {} >{} 2>&1", ShellQuote(dir.string()), ShellQuote(script),
                                      ShellQuote(log.filename().string()));
  if (std::system(cmd.c_str()) != 0) {
    std::ifstream in(log);
    std::string msg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    const std::string disk = WhyTheDiskRefused(svg);
    throw IoError("cannot write", svg.string(),
                  !disk.empty() ? disk
                                : fmt::format("gnuplot failed on {}: {}", (dir / script).string(),
                                              msg.empty() ? std::string("no message") : msg));
  }
  // gnuplot does not check its writes: on a full disk it leaves a cut SVG and exits 0.
  if (!EndsAnSvg(svg)) {
    const std::string disk = WhyTheDiskRefused(svg);
    throw IoError("cannot write", svg.string(),
                  !disk.empty() ? disk : std::string("gnuplot's SVG ends before </svg> (gnuplot reports no failed write)"));
  }
  std::error_code ec;
  fs::remove(log, ec);
}

void WritePlot(const fs::path& dir, const PlotSpec& spec) {
  CreateFolders(dir);
  std::string data = "# x";
  for (const auto& s : spec.series) data += "\t" + s;
  data += "\n";
  for (std::size_t k = 0; k < spec.x.size(); ++k) {
    data += fmt::format("{}", spec.x[k]);
    for (const auto& col : spec.y) data += fmt::format("\t{}", col[k]);
    data += "\n";
  }
  WriteText(dir / (spec.name + ".dat"), data);

  std::string gp;
  gp += "# concord plot: edit and run `gnuplot " + spec.name + ".gp` in this folder.\n";
  gp += "set terminal svg size 960,540 dynamic enhanced font 'sans,13' background rgb 'white'\n";
  gp += "set output " + Quote(spec.name + ".svg") + "\n";
  gp += "set title " + Quote(spec.title) + " noenhanced\n";
  gp += "set xlabel " + Quote(spec.xlabel) + " noenhanced\n";
  gp += "set ylabel " + Quote(spec.ylabel) + " noenhanced\n";
  gp += "set grid lc rgb '#dddddd'\nset key outside right top noenhanced\n";
  if (spec.logy) gp += "set logscale y\n";
  int obj = 1;
  for (std::size_t k = 0; k < spec.shaded.size(); ++k) {
    const auto& sh = spec.shaded[k];
    gp += fmt::format("set object {} rect from {}, graph 0 to {}, graph 1 behind fc rgb '#e8a060' fs transparent solid 0.18 noborder\n",
                      obj++, sh.from, sh.to);
    if (!sh.label.empty())
      gp += fmt::format("set label {} {} at {}, graph {} left font ',10' tc rgb '#a05010' noenhanced\n", k + 1,
                        Quote(sh.label), sh.from, 0.97 - 0.05 * static_cast<double>(k % 4));
  }
  if (!AnyFinitePoint(spec)) {
    // A run that stopped at once, or diverged to non-finite values: gnuplot refuses a plot with
    // no point ("all points y value undefined"), so draw the empty frame, saying why.
    gp += "unset logscale\nset xrange [0:1]\nset yrange [0:1]\n";
    gp += "set label 'no finite values to plot' at graph 0.5, graph 0.5 center\nplot -1 notitle\n";
    WriteText(dir / (spec.name + ".gp"), gp);
    RunGnuplot(dir, spec.name + ".gp");
    return;
  }
  gp += "plot ";
  for (std::size_t s = 0; s < spec.series.size(); ++s) {
    if (s) gp += ", \\\n     ";
    gp += fmt::format("{} using 1:{} with lines lw 1.5 title {}", Quote(spec.name + ".dat"), s + 2,
                      Quote(spec.series[s]));
  }
  gp += "\n";
  WriteText(dir / (spec.name + ".gp"), gp);

  RunGnuplot(dir, spec.name + ".gp");
}

}  // namespace concord
