#include "covsim/io/gnuplot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace fs = std::filesystem;

namespace covsim {
namespace {

std::atomic<unsigned> g_counter{0};

// A shell single-quoted word.
std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

// Removes the temporary folder on every way out of run_gnuplot.
struct TempDir {
  fs::path path;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

std::vector<std::string> plot_extensions(PlotFormats f) {
  switch (f) {
    case PlotFormats::png:
      return {"png"};
    case PlotFormats::png_svg:
      return {"png", "svg"};
    case PlotFormats::png_pdf:
      return {"png", "pdf"};
    case PlotFormats::png_svg_pdf:
      return {"png", "svg", "pdf"};
  }
  return {"png"};
}

bool gnuplot_available() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

std::string gnuplot_terminal(const std::string& script, int width, int height) {
  char pdf_size[64];
  std::snprintf(pdf_size, sizeof pdf_size, "%.4gin,%.4gin", width / 100.0, height / 100.0);
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  return "# Re-run from this folder: gnuplot " + script + " (PNG), or gnuplot -e \"fmt='svg'\" " +
         script + " (or 'pdf')\n" +
         "if (!exists('fmt')) fmt = 'png'\n"
         "if (!exists('outdir')) outdir = ''\n"
         "if (fmt eq 'png') set terminal pngcairo size " +
         size +
         " font 'sans,12' enhanced\n"
         "if (fmt eq 'svg') set terminal svg size " +
         size +
         " font 'sans,16' enhanced dynamic background rgb 'white'\n"
         "if (fmt eq 'pdf') set terminal pdfcairo size " +
         pdf_size +
         " font 'sans,12' fontscale 0.8 linewidth 2 enhanced\n"
         "if (fmt ne 'png' && fmt ne 'svg' && fmt ne 'pdf') print 'fmt: png, svg or pdf'; exit "
         "status 1\n";
}

std::string gnuplot_output(const std::string& stem) {
  return "set output outdir.'" + stem + ".'.fmt";
}

std::vector<std::string> run_gnuplot(const fs::path& dir, const std::string& script,
                                     const std::vector<std::string>& stems,
                                     const std::vector<std::string>& formats) {
  const fs::path script_path = dir / script;
  const std::string where = "'" + script_path.string() + "'";
  const std::string temp_name = ".gnuplot-" + std::to_string(static_cast<long>(::getpid())) + "-" +
                                std::to_string(g_counter++);
  TempDir temp{dir / temp_name};
  std::error_code ec;
  fs::create_directory(temp.path, ec);
  if (ec) {
    throw std::runtime_error("cannot create '" + temp.path.string() + "' to run gnuplot on " +
                             where + ": " + ec.message());
  }
  std::vector<std::string> warnings;
  for (const std::string& ext : formats) {
    // The variables are also valid shell assignments, which the tests' stand-in relies on.
    const std::string vars = "fmt='" + ext + "'; outdir='" + temp_name + "/'";
    const std::string cmd = "cd " + sh_quote(dir.string()) + " && gnuplot -e " + sh_quote(vars) +
                            " " + sh_quote(script) + " 2>&1";
    std::FILE* p = ::popen(cmd.c_str(), "r");
    if (p == nullptr) throw std::runtime_error("cannot run gnuplot on " + where);
    std::string output;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p) != nullptr) output += buf;
    const int status = ::pclose(p);
    if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      throw std::runtime_error("gnuplot failed on " + where + " (" + ext + ")" +
                               (output.empty() ? std::string() : ":\n" + output));
    }
    std::istringstream lines(output);
    std::string line;
    while (std::getline(lines, line)) {
      if (line.find_first_not_of(" \t^") == std::string::npos) continue;
      const std::string w = "gnuplot: " + line;
      if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) warnings.push_back(w);
    }
    for (const std::string& stem : stems) {
      const std::string file = stem + "." + ext;
      if (fs::file_size(temp.path / file, ec) == 0 || ec) {
        throw std::runtime_error("gnuplot did not write '" + (dir / file).string() + "' from " +
                                 where);
      }
    }
  }
  for (const std::string& ext : formats) {
    for (const std::string& stem : stems) {
      const std::string file = stem + "." + ext;
      fs::rename(temp.path / file, dir / file, ec);
      if (ec) {
        throw std::runtime_error("cannot move '" + (temp.path / file).string() + "' to '" +
                                 (dir / file).string() + "': " + ec.message());
      }
    }
  }
  return warnings;
}

}  // namespace covsim
