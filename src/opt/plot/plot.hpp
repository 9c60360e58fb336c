#pragma once
// `kicklab plot RUN`: PNG plots of an optimization run's history (cairo).
//   fitness.png      the fitness of every evaluation (dots, coloured by label) and the best so far (line)
//                    over the evaluation count;
//   <p1>__<p2>.png   a scatter of two parameters, each evaluation a dot coloured by its verdict label
//                    (BEST green, EQUAL blue, WORST red; none: grey), as Figs. 3-5 of Jouandeau & Hugel
//                    (2014); an evaluation range (their first 100 / last 200 iterations) gets the
//                    suffix __<from>-<to>.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "opt/plot/frame.hpp"
#include "opt/plot/history.hpp"

namespace kicklab::opt {

struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
};

// The colour of a label's dots.
Rgb label_colour(Label label);

struct PlotOptions {
  int width = 800;
  int height = 600;
  // Scatter plots only: evaluations with from <= eval < to (to < 0: to the end).
  long from = 0;
  long to = -1;
};

// The mapping the plots use, so that a caller (a test) can find a data point's pixel.
Frame fitness_frame(const History& h, const PlotOptions& options);
Frame scatter_frame(const History& h, std::size_t x, std::size_t y, const PlotOptions& options);

// Each writes one PNG (throws OptError naming the file when it cannot).
void plot_fitness(const History& h, const std::filesystem::path& png, const PlotOptions& options);
void plot_scatter(const History& h, std::size_t x, std::size_t y, const std::filesystem::path& png,
                  const PlotOptions& options);

// Points of several named series, one colour each, with a legend (Fig. 6 of Jouandeau & Hugel: the final
// ball positions of the test kicks per class). The axes take every finite point; a series may be empty.
struct PointSeries {
  std::string name;
  Rgb colour;
  std::vector<std::pair<double, double>> points;
};
Frame points_frame(const std::vector<PointSeries>& series, const PlotOptions& options);
void plot_points(const std::vector<PointSeries>& series, const std::string& x_title, const std::string& y_title,
                 const std::string& title, const std::filesystem::path& png, const PlotOptions& options);
// Distinct colours for series i = 0, 1, ... (cycling after eight).
Rgb series_colour(std::size_t i);

// The file name of a scatter plot: both names with characters other than [A-Za-z0-9_.-] as '_'.
std::string scatter_file_name(const std::string& x, const std::string& y, const PlotOptions& options);

// Reads RUN/history.jsonl (parameters in the order of RUN/task.toml's [[parameter]] list when there is
// one) and writes RUN/plots/fitness.png plus the scatter plots: the pair given, every pair (all_pairs),
// or by default the first two parameters (none for a one-parameter run).
// Returns the PNG paths written.
std::vector<std::filesystem::path> plot_run(const std::filesystem::path& run,
                                            const std::optional<std::pair<std::string, std::string>>& pair,
                                            bool all_pairs, const PlotOptions& options);

}  // namespace kicklab::opt
