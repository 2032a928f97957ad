// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/report/figures.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>

#include "hevctl/core/format.h"
#include "hevctl/report/atomic_file.h"

extern char** environ;  // NOLINT(readability-identifier-naming): POSIX's name

namespace hevctl::report {

namespace fs = std::filesystem;

namespace {

// Okabe-Ito: distinguishable for colour-blind readers; slot 7 is the grey of references.
constexpr const char* kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                    "#E69F00", "#56B4E9", "#000000", "#7F7F7F"};
constexpr int kPaletteSize = sizeof kPalette / sizeof kPalette[0];

std::string csv_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A gnuplot double-quoted string literal (backslash escapes are processed in these).
std::string gp_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string series_name(const study::FigureSeries& s, std::size_t index) {
  return s.label.empty() ? "series " + std::to_string(index + 1) : s.label;
}

void check(const study::Figure& f) {
  if (f.panels.empty()) {
    throw std::invalid_argument("figure '" + f.id + "': no panels");
  }
  for (const study::FigurePanel& p : f.panels) {
    for (const study::FigureSeries& s : p.series) {
      if (s.x.size() != s.y.size()) {
        throw std::invalid_argument("figure '" + f.id + "', series '" + s.label +
                                    "': " + std::to_string(s.x.size()) + " x values but " +
                                    std::to_string(s.y.size()) + " y values");
      }
    }
  }
}

bool finite_point(const study::FigureSeries& s, std::size_t i) {
  return std::isfinite(s.x[i]) && std::isfinite(s.y[i]);
}

std::string block_name(std::size_t panel, std::size_t series) {
  return "$p" + std::to_string(panel) + "s" + std::to_string(series);
}

std::string style_spec(const study::FigureSeries& s, std::size_t index) {
  const int slot = (s.color >= 0 ? s.color : static_cast<int>(index)) % kPaletteSize;
  const std::string colour = std::string("lc rgb \"") + kPalette[slot] + "\"";
  switch (s.style) {
    case study::SeriesStyle::kLine:
      return "with lines " + colour + " lw 1.5";
    case study::SeriesStyle::kDashed:
      return "with lines " + colour + " lw 1.5 dt 2";
    case study::SeriesStyle::kPoints:
      return "with points " + colour + " pt 7 ps 0.7";
    case study::SeriesStyle::kBoxes:
      return "with boxes " + colour + " fs solid 0.6 border lc rgb \"#333333\"";
    case study::SeriesStyle::kSteps:
      return "with steps " + colour + " lw 1.5";
  }
  return "with lines " + colour;
}

// The plot commands of the figure (terminal and output set by the caller).
std::string plot_commands(const study::Figure& f) {
  std::ostringstream os;
  const std::string title =
      f.paper_number.empty() ? f.title : "Fig. " + f.paper_number + " - " + f.title;
  os << "set multiplot layout " << f.panels.size() << ",1 title " << gp_string(title)
     << " font \",12\"\n";
  for (std::size_t p = 0; p < f.panels.size(); ++p) {
    const study::FigurePanel& panel = f.panels[p];
    os << "set title " << gp_string(panel.title) << "\n"
       << "set xlabel " << gp_string(panel.xlabel) << "\n"
       << "set ylabel " << gp_string(panel.ylabel) << "\n";
    if (panel.log_x) {
      os << "set logscale x\nset format x \"%g\"\n";
    } else {
      os << "unset logscale x\nset format x \"% h\"\n";
    }
    os << "set key " << (panel.key_position.empty() ? std::string("top right") : panel.key_position)
       << "\n";
    if (panel.x_range) {
      os << "set xrange [" << core::format_value(panel.x_range->first) << ":"
         << core::format_value(panel.x_range->second) << "]\n";
    } else {
      os << "set autoscale x\n";
    }
    if (panel.y_range) {
      os << "set yrange [" << core::format_value(panel.y_range->first) << ":"
         << core::format_value(panel.y_range->second) << "]\n";
    } else {
      os << "set autoscale y\n";
    }
    std::vector<std::string> parts;
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const study::FigureSeries& series = panel.series[s];
      bool any = false;
      for (std::size_t i = 0; i < series.x.size() && !any; ++i) any = finite_point(series, i);
      if (!any) continue;
      parts.push_back(
          block_name(p, s) + " using 1:2 " + style_spec(series, s) + " " +
          (series.label.empty() ? std::string("notitle") : "title " + gp_string(series.label)));
    }
    if (parts.empty()) {
      // Nothing finite to draw: an empty frame with a note rather than a gnuplot error.
      os << "set label 1 \"no data\" at graph 0.5, graph 0.5 center\n"
         << "set xrange [0:1]\nset yrange [0:1]\nplot NaN notitle\n"
         << "unset label 1\nset autoscale x\n";
      continue;
    }
    os << "plot ";
    for (std::size_t k = 0; k < parts.size(); ++k) os << (k == 0 ? "" : ", \\\n     ") << parts[k];
    os << "\n";
  }
  os << "unset multiplot\n";
  return os.str();
}

std::string tail_of_file(const fs::path& path, std::size_t max_chars) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  if (s.size() > max_chars) s = "..." + s.substr(s.size() - max_chars);
  for (char& c : s)
    if (c == '\n') c = ' ';
  return s;
}

// Runs `program script` with stdout and stderr to `log`; returns the wait status, or throws
// RenderError when the program cannot be started.
int run_program(const std::string& program, const fs::path& script, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string arg0 = program;
  std::string arg1 = script.string();
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  // gnuplot gets the default signal mask: hevctl blocks SIGINT/SIGTERM in every thread for its
  // interrupt cleanup (install_interrupt_cleanup), and a blocked mask survives exec.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, program.c_str(), &actions, &attr, argv, environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw RenderError("cannot run '" + program + "' (" + std::strerror(rc) +
                      "): figures need gnuplot (Debian gnuplot-nox, installed by "
                      "tools/setup-deps.sh); --no-figures skips them");
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw RenderError("waiting for gnuplot: " + std::string(std::strerror(errno)));
  }
  return status;
}

// Whether an image gnuplot wrote is whole. gnuplot does not check its writes: on a full disk it
// leaves a truncated file and exits 0. A PNG ends with its IEND chunk, an SVG with </svg>.
bool image_complete(const fs::path& image) {
  std::ifstream in(image, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  const std::streamoff tail = std::min<std::streamoff>(size, 64);
  in.seekg(size - tail);
  std::string end(static_cast<std::size_t>(tail), '\0');
  in.read(end.data(), tail);
  if (!in) return false;
  if (image.extension() == ".png") return end.ends_with(std::string("IEND\xAE\x42\x60\x82", 8));
  const auto last = end.find_last_not_of(" \t\r\n");
  return last != std::string::npos && end.substr(0, last + 1).ends_with("</svg>");
}

bool is_executable_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

void check_gnuplot(const RenderOptions& options) {
  const std::string& program = options.gnuplot;
  bool found = false;
  if (program.find('/') != std::string::npos) {
    found = is_executable_file(program);
  } else if (!program.empty()) {
    const char* path = std::getenv("PATH");
    std::string dirs = path != nullptr ? path : "";
    std::size_t start = 0;
    while (!found && start <= dirs.size()) {
      const std::size_t colon = std::min(dirs.find(':', start), dirs.size());
      const std::string dir = dirs.substr(start, colon - start);
      found = is_executable_file(fs::path(dir.empty() ? "." : dir) / program);
      start = colon + 1;
    }
  }
  if (!found) {
    throw RenderError("cannot run '" + program +
                      "' (not found on PATH): figures need gnuplot (Debian gnuplot-nox, installed "
                      "by tools/setup-deps.sh); --no-figures skips them");
  }
}

std::string html_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string render_check_script(const std::string& rerun) {
  return R"(<script>
window.addEventListener('load', function () {
  var images = document.images, loaded = 0;
  for (var i = 0; i < images.length; i++)
    if (images[i].complete && images[i].naturalWidth > 0) loaded++;
  var check = document.getElementById('render-check');
  check.setAttribute('data-loaded', String(loaded));
  check.setAttribute('data-total', String(images.length));
  if (images.length > 0)
    check.textContent = 'figures: ' + loaded + ' of ' + images.length + ' loaded' +
        (loaded < images.length ? ' (some are missing: rerun )" +
         rerun + R"()' : '');
});
</script>
)";
}

std::string figures_html(const std::string& title, const std::vector<study::Figure>& figures,
                         const std::string& rerun, const std::string& image_prefix) {
  std::ostringstream os;
  os << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
     << html_escape(title)
     << "</title>\n<style>\nbody { font-family: sans-serif; max-width: 70rem; margin: 1rem auto; "
        "padding: 0 1rem; color: #222; }\nfigure { margin: 1rem 0; } figure img { max-width: "
        "100%; border: 1px solid #eee; }\nfigcaption { font-size: 0.85rem; color: #444; }\n"
        "#render-check { font-size: 0.8rem; color: #666; }\n</style>\n</head>\n<body>\n<h1>"
     << html_escape(title)
     << "</h1>\n<p id=\"render-check\" data-loaded=\"0\" data-total=\"0\">figures: checking "
        "...</p>\n";
  for (const study::Figure& f : figures) {
    const std::string label =
        f.paper_number.empty() ? f.title : "Fig. " + f.paper_number + ": " + f.title;
    const std::string stem = html_escape(image_prefix + f.id);
    os << "<figure id=\"" << html_escape(f.id) << "\"><img src=\"" << stem << ".svg\" alt=\""
       << html_escape(label) << "\"><figcaption><strong>" << html_escape(label) << ".</strong> "
       << html_escape(f.caption) << " Data: <a href=\"" << stem << ".csv\">" << html_escape(f.id)
       << ".csv</a>, <a href=\"" << stem << ".png\">PNG</a>.</figcaption></figure>\n";
  }
  os << render_check_script(rerun) << "</body>\n</html>\n";
  return os.str();
}

std::string figure_csv(const study::Figure& figure) {
  check(figure);
  std::string out = "panel,series,x,y\n";
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const study::FigurePanel& panel = figure.panels[p];
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const study::FigureSeries& series = panel.series[s];
      const std::string prefix =
          std::to_string(p + 1) + "," + csv_quoted(series_name(series, s)) + ",";
      for (std::size_t i = 0; i < series.x.size(); ++i) {
        out += prefix;
        out += core::format_value(series.x[i]);
        out += ',';
        out += core::format_value(series.y[i]);
        out += '\n';
      }
    }
  }
  return out;
}

std::string gnuplot_script(const study::Figure& figure, const fs::path& svg, const fs::path& png,
                           const RenderOptions& options) {
  check(figure);
  std::ostringstream os;
  os << "# " << figure.id << ": written by hevctl (report::gnuplot_script)\n";
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    for (std::size_t s = 0; s < figure.panels[p].series.size(); ++s) {
      const study::FigureSeries& series = figure.panels[p].series[s];
      os << block_name(p, s) << " << EOD\n";
      for (std::size_t i = 0; i < series.x.size(); ++i) {
        if (!finite_point(series, i)) continue;
        char buf[80];
        std::snprintf(buf, sizeof buf, "%.10g %.10g\n", series.x[i], series.y[i]);
        os << buf;
      }
      os << "EOD\n";
    }
  }
  const int height = 60 + options.panel_height * static_cast<int>(figure.panels.size());
  const std::string plot = plot_commands(figure);
  os << "reset\nset grid lc rgb \"#dddddd\"\nset key top right opaque box lc rgb \"#bbbbbb\"\n"
     << "set border lc rgb \"#444444\"\nset mxtics\n";
  os << "set terminal svg size " << options.width << "," << height
     << " noenhanced font \"sans,11\" background rgb \"white\"\n"
     << "set output " << gp_string(svg.string()) << "\n"
     << plot << "set output\n";
  if (options.png) {
    os << "set terminal pngcairo size " << options.width << "," << height
       << " noenhanced font \"sans,10\" background rgb \"white\"\n"
       << "set output " << gp_string(png.string()) << "\n"
       << plot << "set output\n";
  }
  os << "undefine $*\n";
  return os.str();
}

std::vector<fs::path> render_figures(const std::vector<study::Figure>& figures, const fs::path& dir,
                                     const RenderOptions& options) {
  prepare_output_directory(dir);
  std::vector<fs::path> written;
  if (figures.empty()) return written;
  std::optional<TemporaryOutput> staging;
  const fs::path tmp = make_temporary_directory(dir, staging);
  struct Cleanup {
    fs::path path;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  } cleanup{tmp};

  std::string script;
  std::vector<std::string> csv;
  for (const study::Figure& f : figures) {
    script += gnuplot_script(f, tmp / (f.id + ".svg"), tmp / (f.id + ".png"), options);
    csv.push_back(figure_csv(f));
  }
  const fs::path script_path = tmp / "figures.gp";
  const fs::path log_path = tmp / "gnuplot.log";
  try {
    write_file_atomic(script_path, script);
  } catch (const OutputIoError& e) {
    // Name the figure, not the staging directory's script: "cannot write 'FIGURE': <reason>".
    const std::string what = e.what();
    const auto reason = what.rfind("': ");
    throw OutputIoError("cannot write '" + (dir / (figures.front().id + ".svg")).string() +
                        (reason == std::string::npos ? "'" : what.substr(reason)));
  }
  const int status = run_program(options.gnuplot, script_path, log_path);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw_if_no_room(tmp, dir / (figures.front().id + ".svg"));  // a full disk: exit 1, named
    record_output_failure();
    throw RenderError("gnuplot failed (" +
                      (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                         : std::string("killed by a signal")) +
                      "): " + tail_of_file(log_path, 400));
  }
  std::vector<std::string> extensions = {".svg"};
  if (options.png) extensions.emplace_back(".png");
  for (const study::Figure& f : figures) {
    for (const std::string& ext : extensions) {
      std::error_code ec;
      const fs::path image = tmp / (f.id + ext);
      if (!fs::is_regular_file(image, ec) || fs::file_size(image, ec) == 0) {
        throw_if_no_room(tmp, dir / image.filename());  // a full disk: exit 1, named
        record_output_failure();
        throw RenderError("gnuplot wrote no " + image.filename().string() + ": " +
                          tail_of_file(log_path, 400));
      }
      if (!image_complete(image)) {
        throw_if_no_room(tmp, dir / image.filename());
        record_output_failure();
        throw RenderError("gnuplot wrote an incomplete " + image.filename().string() + ": " +
                          tail_of_file(log_path, 400));
      }
    }
  }
  for (std::size_t k = 0; k < figures.size(); ++k) {
    const study::Figure& f = figures[k];
    for (const std::string& ext : extensions) {
      const fs::path target = dir / (f.id + ext);
      rename_into_output(tmp / (f.id + ext), target);
      written.push_back(target);
    }
    const fs::path data = dir / (f.id + ".csv");
    write_file_atomic(data, csv[k]);
    written.push_back(data);
  }
  return written;
}

}  // namespace hevctl::report
