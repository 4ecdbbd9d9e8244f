// The one place covsim runs gnuplot: the formats a figure is drawn in (PNG always, SVG and PDF
// beside it on request), the script lines that pick the terminal and name the outputs, and the
// runner that draws each format into a temporary folder and moves the finished files into
// place, so a failing gnuplot never leaves a half-written figure.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace covsim {

/// The files each figure is written as (scene key outputs.plot_formats).
enum class PlotFormats { png, png_svg, png_pdf, png_svg_pdf };

/// The extensions of `f`, png first: {"png"}, {"png", "svg"}, {"png", "pdf"} or all three.
std::vector<std::string> plot_extensions(PlotFormats f);

/// The warning of a writer that found no gnuplot.
inline constexpr char kGnuplotMissing[] = "gnuplot not found: plots skipped (install gnuplot-nox)";

/// True when `gnuplot --version` runs successfully.
bool gnuplot_available();

/// The head of a script that draws in any format: the variables `fmt` ('png', 'svg' or 'pdf';
/// 'png' unless given) and `outdir` (prefix of the output files, '' unless given), and the
/// terminal for `fmt` at width x height pixels (PDF: 100 pixels to the inch; fonts and lines
/// scaled so that text and curves keep about the PNG's proportions in all three).
/// `script` is the file's name, for the comment on how to re-run it.
std::string gnuplot_terminal(const std::string& script, int width, int height);

/// The line that sends what follows to the figure `stem` (no extension) in the chosen format:
/// "set output outdir.'<stem>.'.fmt". `stem` is a plain file name (letters, digits, '_', '-').
std::string gnuplot_output(const std::string& stem);

/// Runs `dir`/`script` (which begins with gnuplot_terminal) once per extension of `formats`,
/// from `dir`, into a fresh temporary folder in `dir`; when every run succeeded and wrote every
/// `<stem>.<ext>` of `stems`, renames them into `dir` (each file appears whole) and removes the
/// folder. Returns gnuplot's output, one "gnuplot: <line>" warning per distinct non-blank line.
/// Throws std::runtime_error naming the script when gnuplot cannot start, fails (with its
/// output) or leaves a figure unwritten or empty; then no figure of that call reaches `dir`.
std::vector<std::string> run_gnuplot(const std::filesystem::path& dir, const std::string& script,
                                     const std::vector<std::string>& stems,
                                     const std::vector<std::string>& formats);

}  // namespace covsim
