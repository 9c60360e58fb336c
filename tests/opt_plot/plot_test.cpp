// `kicklab plot`'s library: a synthetic history.jsonl is plotted, and the PNGs are read back with cairo to
// check their size and that the pixels at known data points have their label's colour.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>

#include "opt/plot/plot.hpp"
#include "opt/space.hpp"
#include "temp_file.hpp"

namespace kicklab::opt {
namespace {

namespace fs = std::filesystem;

const char* const kLabels[] = {"BEST", "EQUAL", "WORST"};

// Row i: a = i % 6, b = i / 6 (a grid, so no two dots touch), c = 0.1 i, label BEST/EQUAL/WORST in turn;
// fitness rises by 1 on BEST rows and is 5 below the best on the others.
std::string history_text(int rows, bool labels) {
  std::string out;
  double best = 0.0;
  for (int i = 0; i < rows; ++i) {
    const double fitness = i % 3 == 0 ? (best = best + 1.0) : best - 5.0;
    const std::string info = labels ? std::string("{\"label\":\"") + kLabels[i % 3] + "\",\"generation\":0}" : "{}";
    out += "{\"eval\":" + std::to_string(i) + ",\"id\":" + std::to_string(i) + ",\"x\":{\"a\":" +
           std::to_string(i % 6) + ",\"b\":" + std::to_string(i / 6) + ",\"c\":" + std::to_string(0.1 * i) +
           "},\"trials\":[{\"value\":" + std::to_string(fitness) + ",\"success\":true}],\"fitness\":" +
           std::to_string(fitness) + ",\"info\":" + info + ",\"best_fitness\":" + std::to_string(best) +
           ",\"time_s\":" + std::to_string(0.5 * i) + "}\n";
  }
  return out;
}

class RunFolder {
 public:
  explicit RunFolder(const std::string& name, const std::string& history) : path_(testing::unique_temp_path(name)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
    std::ofstream(path_ / "history.jsonl") << history;
  }
  ~RunFolder() { fs::remove_all(path_); }
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct Image {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface{nullptr, cairo_surface_destroy};
  int width() const { return cairo_image_surface_get_width(surface.get()); }
  int height() const { return cairo_image_surface_get_height(surface.get()); }
  Rgb pixel(double x, double y) const {
    const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    const std::uint32_t p = *reinterpret_cast<const std::uint32_t*>(data + iy * stride + 4 * ix);
    return {((p >> 16) & 0xff) / 255.0, ((p >> 8) & 0xff) / 255.0, (p & 0xff) / 255.0};
  }
};

Image load(const fs::path& png) {
  Image img;
  img.surface.reset(cairo_image_surface_create_from_png(png.c_str()));
  EXPECT_EQ(cairo_surface_status(img.surface.get()), CAIRO_STATUS_SUCCESS) << png;
  cairo_surface_flush(img.surface.get());
  return img;
}

void expect_colour(const Rgb& got, const Rgb& want, const std::string& what) {
  constexpr double kTolerance = 2.5 / 255.0;
  EXPECT_NEAR(got.r, want.r, kTolerance) << what;
  EXPECT_NEAR(got.g, want.g, kTolerance) << what;
  EXPECT_NEAR(got.b, want.b, kTolerance) << what;
}

Label label_of_row(int i) { return i % 3 == 0 ? Label::Best : i % 3 == 1 ? Label::Equal : Label::Worst; }

TEST(OptPlot, ScatterDotsHaveTheirLabelColour) {
  constexpr int kRows = 30;
  RunFolder run("plot-scatter", history_text(kRows, true));
  PlotOptions options;
  options.width = 640;
  options.height = 480;
  const auto written = plot_run(run.path(), std::make_pair(std::string("a"), std::string("b")), false, options);
  ASSERT_EQ(written.size(), 2u);
  EXPECT_EQ(written[0], run.path() / "plots" / "fitness.png");
  EXPECT_EQ(written[1], run.path() / "plots" / "a__b.png");
  for (const fs::path& p : written) EXPECT_TRUE(fs::exists(p)) << p;

  const Image img = load(written[1]);
  EXPECT_EQ(img.width(), 640);
  EXPECT_EQ(img.height(), 480);
  const History h = read_history(run.path() / "history.jsonl");
  ASSERT_EQ(h.names, (std::vector<std::string>{"a", "b", "c"}));
  const Frame f = scatter_frame(h, 0, 1, options);
  for (int i = 0; i < kRows; ++i) {
    const double a = i % 6, b = i / 6;
    expect_colour(img.pixel(f.px(a), f.py(b)), label_colour(label_of_row(i)), "row " + std::to_string(i));
  }
  // Between the dots: the background (white) or a grid line (light grey), never a label colour.
  const Rgb between = img.pixel(f.px(0.5), f.py(0.5));
  EXPECT_GT(between.r + between.g + between.b, 2.5);
}

TEST(OptPlot, FitnessPlotShowsEveryEvaluationAndTheBest) {
  constexpr int kRows = 30;
  RunFolder run("plot-fitness", history_text(kRows, true));
  PlotOptions options;  // 800 x 600
  plot_run(run.path(), std::nullopt, false, options);
  const Image img = load(run.path() / "plots" / "fitness.png");
  EXPECT_EQ(img.width(), 800);
  EXPECT_EQ(img.height(), 600);
  const History h = read_history(run.path() / "history.jsonl");
  const Frame f = fitness_frame(h, options);
  EXPECT_LE(f.y.lo, -4.0);  // the lowest fitness (1 - 5) is inside the range
  EXPECT_GE(f.y.hi, 10.0);  // the best (10)
  // A WORST evaluation, 5 below the best line: red.
  expect_colour(img.pixel(f.px(2.0), f.py(h.rows[2].fitness)), label_colour(Label::Worst), "row 2");
  // The best-so-far line over evaluation 14 (best 5 since evaluation 12): black.
  expect_colour(img.pixel(f.px(14.0), f.py(5.0)), {0.0, 0.0, 0.0}, "best line");
  // Default pair: the first two parameters.
  EXPECT_TRUE(fs::exists(run.path() / "plots" / "a__b.png"));
}

TEST(OptPlot, NoLabelGivesOneColourAndAllPairsEveryPair) {
  RunFolder run("plot-nolabel", history_text(12, false));
  PlotOptions options;
  const auto written = plot_run(run.path(), std::nullopt, true, options);
  ASSERT_EQ(written.size(), 4u);  // fitness + a__b, a__c, b__c
  EXPECT_EQ(written[3].filename(), "b__c.png");
  const History h = read_history(run.path() / "history.jsonl");
  EXPECT_FALSE(h.has_labels());
  const Image img = load(run.path() / "plots" / "a__c.png");
  const Frame f = scatter_frame(h, 0, 2, options);
  for (int i = 0; i < 12; ++i) {
    expect_colour(img.pixel(f.px(i % 6), f.py(0.1 * i)), label_colour(Label::None), "row " + std::to_string(i));
  }
}

TEST(OptPlot, EvaluationRangeLikeTheFirstHundredIterations) {
  RunFolder run("plot-range", history_text(30, true));
  PlotOptions options;
  options.from = 0;
  options.to = 12;
  const auto written = plot_run(run.path(), std::make_pair(std::string("b"), std::string("a")), false, options);
  ASSERT_EQ(written.size(), 2u);
  EXPECT_EQ(written[1].filename(), "b__a__0-12.png");
  const History h = read_history(run.path() / "history.jsonl");
  const Frame f = scatter_frame(h, 1, 0, options);
  EXPECT_LE(f.x.hi, 2.0);  // b of rows 0..11 is 0 or 1
  const Image img = load(written[1]);
  expect_colour(img.pixel(f.px(1.0), f.py(5.0)), label_colour(label_of_row(11)), "row 11");
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const OptError& e) {
    return e.what();
  }
  return "";
}

TEST(OptPlot, MalformedHistoryNamesFileAndLine) {
  std::string text = history_text(5, true);
  text.insert(text.find('\n', text.find('\n') + 1) + 1, "{\"eval\": 2, \"x\": {\"a\": 1,\n");  // line 3
  RunFolder run("plot-bad", text);
  const std::string e = error_of([&] { plot_run(run.path(), std::nullopt, false, PlotOptions{}); });
  EXPECT_NE(e.find((run.path() / "history.jsonl").string() + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("not a JSON line"), std::string::npos) << e;

  RunFolder no_fitness("plot-nofit", "{\"x\":{\"a\":1,\"b\":2},\"fitness\":1}\n{\"x\":{\"a\":1,\"b\":2}}\n");
  const std::string m = error_of([&] { read_history(no_fitness.path() / "history.jsonl"); });
  EXPECT_NE(m.find("history.jsonl:2: missing 'fitness'"), std::string::npos) << m;

  RunFolder other_names("plot-names", "{\"x\":{\"a\":1,\"b\":2},\"fitness\":1}\n{\"x\":{\"a\":1},\"fitness\":1}\n");
  EXPECT_NE(error_of([&] { read_history(other_names.path() / "history.jsonl"); }).find(":2: the parameters differ"),
            std::string::npos);

  const fs::path missing = testing::unique_temp_path("plot-missing");
  const std::string m2 = error_of([&] { plot_run(missing, std::nullopt, false, PlotOptions{}); });
  EXPECT_NE(m2.find((missing / "history.jsonl").string() + ": cannot open"), std::string::npos) << m2;

  RunFolder good("plot-unknown", history_text(3, true));
  const std::string u = error_of([&] { plot_run(good.path(), std::make_pair(std::string("a"), std::string("z")), false, PlotOptions{}); });
  EXPECT_NE(u.find("no parameter 'z'"), std::string::npos) << u;
  EXPECT_NE(u.find("a, b, c"), std::string::npos) << u;
}

TEST(OptPlot, NiceTicks) {
  const Range r = nice_range(0.13, 9.7);  // padded by 5% of 9.57
  EXPECT_NEAR(r.lo, 0.13 - 0.4785, 1e-12);
  EXPECT_NEAR(r.hi, 9.7 + 0.4785, 1e-12);
  EXPECT_EQ(nice_ticks(r), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const Range one = nice_range(3.0, 3.0);
  EXPECT_LT(one.lo, 3.0);
  EXPECT_GT(one.hi, 3.0);
}

}  // namespace
}  // namespace kicklab::opt

namespace kicklab::opt {
namespace {

// history.jsonl's "x" objects have sorted keys; the run's task.toml gives the task's own order.
TEST(OptPlot, TaskFileOrdersTheParameters) {
  RunFolder run("plot-order", history_text(6, true));
  std::ofstream(run.path() / "task.toml") << "[[parameter]]\nname = \"c\"\nmin = 0.0\nmax = 1.0\ninitial = 0.5\n"
                                             "[[parameter]]\nname = \"a\"\nmin = 0.0\nmax = 6.0\ninitial = 1.0\n"
                                             "[[parameter]]\nname = \"b\"\nmin = 0.0\nmax = 6.0\ninitial = 1.0\n";
  const auto written = plot_run(run.path(), std::nullopt, false, PlotOptions{});
  ASSERT_EQ(written.size(), 2u);
  EXPECT_EQ(written[1].filename(), "c__a.png");
  History h = read_history(run.path() / "history.jsonl");
  reorder(h, {"c", "a", "b"});
  EXPECT_EQ(h.names, (std::vector<std::string>{"c", "a", "b"}));
  EXPECT_DOUBLE_EQ(h.rows[5].x[0], 0.5);  // c of row 5
  EXPECT_DOUBLE_EQ(h.rows[5].x[1], 5.0);  // a of row 5
  reorder(h, {"c", "a"});                 // not the same set of names: unchanged
  EXPECT_EQ(h.names.size(), 3u);
  // A run of a subset: the task's order holds more names than the history.
  reorder(h, {"d", "b", "e", "a", "c"});
  EXPECT_EQ(h.names, (std::vector<std::string>{"b", "a", "c"}));
  EXPECT_DOUBLE_EQ(h.rows[5].x[1], 5.0);  // a of row 5
}

// Fig. 6 of the kick paper: final ball positions, one colour per class.
TEST(OptPlot, PointSeriesHaveTheirColours) {
  const fs::path png = testing::unique_temp_path("points.png");
  std::vector<PointSeries> series;
  for (std::size_t c = 0; c < 4; ++c) {
    PointSeries s;
    s.name = c == 0 ? "expert" : "C" + std::to_string(c);
    s.colour = series_colour(c);
    for (int i = 0; i < 3; ++i) s.points.emplace_back(7.0 + 1.0 * static_cast<double>(c), -1.0 + 0.4 * i);
    series.push_back(s);
  }
  series[0].points.emplace_back(std::nan(""), 0.0);  // not shown, not in the axes' range
  PlotOptions options;
  plot_points(series, "longitudinal [m]", "lateral [m]", "final ball positions", png, options);
  const Frame f = points_frame(series, options);
  EXPECT_LT(f.x.lo, 7.0);
  EXPECT_GT(f.x.hi, 10.0);
  const Image img = load(png);
  EXPECT_EQ(img.width(), options.width);
  for (const PointSeries& s : series) {
    for (const auto& [x, y] : s.points) {
      if (!std::isfinite(x)) continue;
      expect_colour(img.pixel(f.px(x), f.py(y)), s.colour, s.name);
    }
  }
  EXPECT_NE(series_colour(1).r, series_colour(2).r);
  EXPECT_THROW(points_frame({PointSeries{}}, options), OptError);
  fs::remove(png);
}

}  // namespace
}  // namespace kicklab::opt
