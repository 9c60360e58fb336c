#include "opt/plot/plot.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <toml++/toml.h>

#include "opt/space.hpp"

namespace kicklab::opt {

namespace {

namespace fs = std::filesystem;

// Looks: sizes in pixels, colours as cairo's 0..1 components.
constexpr double kFontSize = 13.0;
constexpr double kTitleFontSize = 15.0;
constexpr double kTickLength = 5.0;
constexpr double kScatterDotRadius = 4.0;
constexpr double kFitnessDotRadius = 2.5;
constexpr double kBestLineWidth = 2.0;
constexpr Rgb kInk{0.0, 0.0, 0.0};
constexpr Rgb kGrid{0.88, 0.88, 0.88};
constexpr Rgb kBestLine{0.0, 0.0, 0.0};

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

// A white image with a cairo context on it.
class Canvas {
 public:
  Canvas(int width, int height)
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)), cr_(cairo_create(surface_.get())) {
    if (cairo_surface_status(surface_.get()) != CAIRO_STATUS_SUCCESS) {
      throw OptError(fmt::format("plot: cannot make a {}x{} image", width, height));
    }
    cairo_set_source_rgb(cr_.get(), 1.0, 1.0, 1.0);
    cairo_paint(cr_.get());
    cairo_select_font_face(cr_.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_.get(), kFontSize);
  }
  cairo_t* cr() const { return cr_.get(); }
  void write(const fs::path& png) const {
    cairo_surface_flush(surface_.get());
    const cairo_status_t status = cairo_surface_write_to_png(surface_.get(), png.c_str());
    if (status != CAIRO_STATUS_SUCCESS) {
      throw OptError(png.string() + ": cannot write the PNG (" + cairo_status_to_string(status) + ")");
    }
  }

 private:
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface_;
  std::unique_ptr<cairo_t, ContextDeleter> cr_;
};

void colour(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

// Text with its anchor at (x, y): ax, ay in [0, 1] pick the point of the text's box (0.5, 0.5: centre).
void text(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - e.x_bearing - ax * e.width, y - e.y_bearing - ay * e.height);
  cairo_show_text(cr, s.c_str());
}

std::string tick_text(double v) { return fmt::format("{:.6g}", v); }

void draw_axes(cairo_t* cr, const Frame& f, const std::string& x_title, const std::string& y_title,
               const std::string& title) {
  const double x0 = f.left, x1 = f.width - f.right, y0 = f.height - f.bottom, y1 = f.top;
  cairo_set_line_width(cr, 1.0);
  for (double t : nice_ticks(f.x)) {
    const double p = std::round(f.px(t)) + 0.5;
    colour(cr, kGrid);
    cairo_move_to(cr, p, y0);
    cairo_line_to(cr, p, y1);
    cairo_stroke(cr);
    colour(cr, kInk);
    cairo_move_to(cr, p, y0);
    cairo_line_to(cr, p, y0 + kTickLength);
    cairo_stroke(cr);
    text(cr, tick_text(t), p, y0 + kTickLength + 3.0, 0.5, 0.0);
  }
  for (double t : nice_ticks(f.y)) {
    const double p = std::round(f.py(t)) + 0.5;
    colour(cr, kGrid);
    cairo_move_to(cr, x0, p);
    cairo_line_to(cr, x1, p);
    cairo_stroke(cr);
    colour(cr, kInk);
    cairo_move_to(cr, x0 - kTickLength, p);
    cairo_line_to(cr, x0, p);
    cairo_stroke(cr);
    text(cr, tick_text(t), x0 - kTickLength - 3.0, p, 1.0, 0.5);
  }
  colour(cr, kInk);
  cairo_rectangle(cr, x0 + 0.5, y1 + 0.5, x1 - x0, y0 - y1);
  cairo_stroke(cr);
  text(cr, x_title, 0.5 * (x0 + x1), f.height - 6.0, 0.5, 1.0);
  cairo_save(cr);
  cairo_translate(cr, 14.0, 0.5 * (y0 + y1));
  cairo_rotate(cr, -std::numbers::pi / 2.0);
  text(cr, y_title, 0.0, 0.0, 0.5, 0.5);
  cairo_restore(cr);
  cairo_set_font_size(cr, kTitleFontSize);
  text(cr, title, x0, 0.5 * f.top, 0.0, 0.5);
  cairo_set_font_size(cr, kFontSize);
}

const char* label_name(Label l) {
  switch (l) {
    case Label::Best: return "BEST";
    case Label::Equal: return "EQUAL";
    case Label::Worst: return "WORST";
    case Label::Other: return "other";
    case Label::None: return "evaluation";
  }
  return "";
}

// A legend of the labels present, right-aligned in the top margin (never over the data).
void draw_legend(cairo_t* cr, const Frame& f, const History& h) {
  double x = f.width - f.right;
  const Label order[] = {Label::Worst, Label::Other, Label::Equal, Label::Best};
  for (Label l : order) {
    if (std::none_of(h.rows.begin(), h.rows.end(), [l](const HistoryRow& r) { return r.label == l; })) continue;
    cairo_text_extents_t e;
    cairo_text_extents(cr, label_name(l), &e);
    x -= e.x_advance;
    colour(cr, kInk);
    text(cr, label_name(l), x, 0.5 * f.top, 0.0, 0.5);
    x -= kScatterDotRadius + 4.0;
    colour(cr, label_colour(l));
    cairo_arc(cr, x, 0.5 * f.top, kScatterDotRadius, 0.0, 2.0 * std::numbers::pi);
    cairo_fill(cr);
    x -= kScatterDotRadius + 14.0;
  }
}

void clip_to_plot(cairo_t* cr, const Frame& f) {
  cairo_rectangle(cr, f.left, f.top, f.width - f.left - f.right, f.height - f.top - f.bottom);
  cairo_clip(cr);
}

void dot(cairo_t* cr, double x, double y, double radius, const Rgb& c) {
  colour(cr, c);
  cairo_arc(cr, x, y, radius, 0.0, 2.0 * std::numbers::pi);
  cairo_fill(cr);
}

// Draw order: unlabelled and WORST first, BEST last, so the best points are on top.
int layer(Label l) {
  switch (l) {
    case Label::None: return 0;
    case Label::Other: return 1;
    case Label::Worst: return 2;
    case Label::Equal: return 3;
    case Label::Best: return 4;
  }
  return 0;
}

bool in_range(const HistoryRow& r, const PlotOptions& o) { return r.eval >= o.from && (o.to < 0 || r.eval < o.to); }

void check_size(const PlotOptions& o) {
  if (o.width < 200 || o.height < 150) throw OptError(fmt::format("plot: {}x{} is too small (at least 200x150)", o.width, o.height));
}

std::string safe(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '.' || c == '-';
    if (!ok) c = '_';
  }
  return out;
}

}  // namespace

Rgb label_colour(Label label) {
  switch (label) {
    case Label::Best: return {0.0, 0.6, 0.0};
    case Label::Equal: return {0.0, 0.0, 0.8};
    case Label::Worst: return {0.8, 0.0, 0.0};
    case Label::Other: return {0.6, 0.4, 0.0};
    case Label::None: return {0.4, 0.4, 0.4};
  }
  return {};
}

Frame fitness_frame(const History& h, const PlotOptions& options) {
  check_size(options);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const HistoryRow& r : h.rows) {
    for (double v : {r.fitness, r.best_fitness}) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  Frame f;
  f.width = options.width;
  f.height = options.height;
  f.x = nice_range(static_cast<double>(h.rows.front().eval), static_cast<double>(h.rows.back().eval));
  f.y = nice_range(lo, hi);
  return f;
}

Frame scatter_frame(const History& h, std::size_t x, std::size_t y, const PlotOptions& options) {
  check_size(options);
  if (x >= h.names.size() || y >= h.names.size()) throw OptError("plot: parameter index out of range");
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const HistoryRow& r : h.rows) {
    if (!in_range(r, options)) continue;
    xlo = std::min(xlo, r.x[x]);
    xhi = std::max(xhi, r.x[x]);
    ylo = std::min(ylo, r.x[y]);
    yhi = std::max(yhi, r.x[y]);
  }
  if (!std::isfinite(xlo)) {
    throw OptError(fmt::format("plot: no evaluation in [{}, {})", options.from,
                               options.to < 0 ? std::string("end") : std::to_string(options.to)));
  }
  Frame f;
  f.width = options.width;
  f.height = options.height;
  f.x = nice_range(xlo, xhi);
  f.y = nice_range(ylo, yhi);
  return f;
}

void plot_fitness(const History& h, const fs::path& png, const PlotOptions& options) {
  const Frame f = fitness_frame(h, options);
  Canvas canvas(f.width, f.height);
  cairo_t* cr = canvas.cr();
  draw_axes(cr, f, "evaluation", "fitness", fmt::format("fitness of {} evaluations, best so far", h.rows.size()));
  draw_legend(cr, f, h);
  cairo_save(cr);
  clip_to_plot(cr, f);
  for (int l = 0; l <= layer(Label::Best); ++l) {
    for (const HistoryRow& r : h.rows) {
      if (layer(r.label) != l || !std::isfinite(r.fitness)) continue;
      dot(cr, f.px(static_cast<double>(r.eval)), f.py(r.fitness), kFitnessDotRadius, label_colour(r.label));
    }
  }
  colour(cr, kBestLine);
  cairo_set_line_width(cr, kBestLineWidth);
  bool started = false;
  double last = 0.0;
  for (const HistoryRow& r : h.rows) {
    if (!std::isfinite(r.best_fitness)) continue;
    const double px = f.px(static_cast<double>(r.eval));
    if (!started) {
      cairo_move_to(cr, px, f.py(r.best_fitness));
      started = true;
    } else {
      cairo_line_to(cr, px, f.py(last));  // the best holds until this evaluation
      cairo_line_to(cr, px, f.py(r.best_fitness));
    }
    last = r.best_fitness;
  }
  if (started) cairo_stroke(cr);
  cairo_restore(cr);
  canvas.write(png);
}

void plot_scatter(const History& h, std::size_t x, std::size_t y, const fs::path& png, const PlotOptions& options) {
  const Frame f = scatter_frame(h, x, y, options);
  Canvas canvas(f.width, f.height);
  cairo_t* cr = canvas.cr();
  long shown = 0;
  for (const HistoryRow& r : h.rows) shown += in_range(r, options) ? 1 : 0;
  std::string title = fmt::format("{} vs {}, {} evaluations", h.names[y], h.names[x], shown);
  if (options.from > 0 || options.to >= 0) {
    title += fmt::format(" ({} to {})", options.from, options.to < 0 ? std::string("end") : std::to_string(options.to));
  }
  draw_axes(cr, f, h.names[x], h.names[y], title);
  draw_legend(cr, f, h);
  cairo_save(cr);
  clip_to_plot(cr, f);
  for (int l = 0; l <= layer(Label::Best); ++l) {
    for (const HistoryRow& r : h.rows) {
      if (layer(r.label) != l || !in_range(r, options)) continue;
      dot(cr, f.px(r.x[x]), f.py(r.x[y]), kScatterDotRadius, label_colour(r.label));
    }
  }
  cairo_restore(cr);
  canvas.write(png);
}

Rgb series_colour(std::size_t i) {
  static const Rgb colours[] = {{0.0, 0.0, 0.0}, {0.85, 0.1, 0.1}, {0.0, 0.6, 0.0}, {0.0, 0.3, 0.9},
                                {0.9, 0.55, 0.0}, {0.6, 0.2, 0.7}, {0.0, 0.65, 0.65}, {0.5, 0.5, 0.5}};
  return colours[i % std::size(colours)];
}

Frame points_frame(const std::vector<PointSeries>& series, const PlotOptions& options) {
  check_size(options);
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const PointSeries& s : series) {
    for (const auto& [x, y] : s.points) {
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      xlo = std::min(xlo, x);
      xhi = std::max(xhi, x);
      ylo = std::min(ylo, y);
      yhi = std::max(yhi, y);
    }
  }
  if (!std::isfinite(xlo)) throw OptError("plot: no finite point to show");
  Frame f;
  f.width = options.width;
  f.height = options.height;
  f.x = nice_range(xlo, xhi);
  f.y = nice_range(ylo, yhi);
  return f;
}

void plot_points(const std::vector<PointSeries>& series, const std::string& x_title, const std::string& y_title,
                 const std::string& title, const fs::path& png, const PlotOptions& options) {
  const Frame f = points_frame(series, options);
  Canvas canvas(f.width, f.height);
  cairo_t* cr = canvas.cr();
  draw_axes(cr, f, x_title, y_title, title);
  // The legend right-aligned in the top margin, in the series' order read from the left.
  double x = f.width - f.right;
  for (auto it = series.rbegin(); it != series.rend(); ++it) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, it->name.c_str(), &e);
    x -= e.x_advance;
    colour(cr, kInk);
    text(cr, it->name, x, 0.5 * f.top, 0.0, 0.5);
    x -= kScatterDotRadius + 4.0;
    dot(cr, x, 0.5 * f.top, kScatterDotRadius, it->colour);
    x -= kScatterDotRadius + 14.0;
  }
  cairo_save(cr);
  clip_to_plot(cr, f);
  for (const PointSeries& s : series) {
    for (const auto& [px, py] : s.points) {
      if (std::isfinite(px) && std::isfinite(py)) dot(cr, f.px(px), f.py(py), kScatterDotRadius, s.colour);
    }
  }
  cairo_restore(cr);
  canvas.write(png);
}

std::string scatter_file_name(const std::string& x, const std::string& y, const PlotOptions& options) {
  std::string name = safe(x) + "__" + safe(y);
  if (options.from > 0 || options.to >= 0) {
    name += fmt::format("__{}-{}", options.from, options.to < 0 ? std::string("end") : std::to_string(options.to));
  }
  return name + ".png";
}

std::vector<fs::path> plot_run(const fs::path& run, const std::optional<std::pair<std::string, std::string>>& pair,
                               bool all_pairs, const PlotOptions& options) {
  History h = read_history(run / "history.jsonl");
  // The run's copy of the task gives the parameters' own order (the history's is alphabetical). Plots do
  // not need the task, so a run folder without a readable one keeps the history's order.
  const fs::path task = run / "task.toml";
  if (fs::exists(task)) {
    try {
      reorder(h, SearchSpace::from_toml(toml::parse_file(task.string()), task.string()).names());
    } catch (const std::exception&) {
    }
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (pair) {
    const std::size_t x = h.index_of(pair->first);
    const std::size_t y = h.index_of(pair->second);
    if (x == y) throw OptError("plot: --x and --y name the same parameter '" + pair->first + "'");
    pairs.emplace_back(x, y);
  } else if (all_pairs) {
    for (std::size_t i = 0; i < h.names.size(); ++i) {
      for (std::size_t j = i + 1; j < h.names.size(); ++j) pairs.emplace_back(i, j);
    }
  } else if (h.names.size() >= 2) {
    pairs.emplace_back(0, 1);
  }
  const fs::path folder = run / "plots";
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw OptError(folder.string() + ": cannot create (" + ec.message() + ")");
  std::vector<fs::path> written;
  plot_fitness(h, folder / "fitness.png", options);
  written.push_back(folder / "fitness.png");
  for (const auto& [x, y] : pairs) {
    const fs::path png = folder / scatter_file_name(h.names[x], h.names[y], options);
    plot_scatter(h, x, y, png, options);
    written.push_back(png);
  }
  return written;
}

}  // namespace kicklab::opt
