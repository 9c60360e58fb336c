// `kicklab plot RUN [--x NAME --y NAME] [--all-pairs]`: PNG plots of an optimization run folder's
// history (src/opt/plot/plot.hpp): RUN/plots/fitness.png and the scatter of two parameters coloured by
// the verdict label; prints the path of every PNG written. A missing or malformed history is one error
// naming the file and line, and exit code 1.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "apps/commands.hpp"
#include "opt/plot/plot.hpp"

namespace kicklab::apps {

namespace {

struct PlotArgs {
  std::string run;
  std::string x;
  std::string y;
  bool all_pairs = false;
  opt::PlotOptions options;
};

int run_plot(const PlotArgs& args) {
  if (args.x.empty() != args.y.empty()) throw std::runtime_error("--x and --y go together");
  if (args.all_pairs && !args.x.empty()) throw std::runtime_error("--all-pairs or --x/--y, not both");
  std::optional<std::pair<std::string, std::string>> pair;
  if (!args.x.empty()) pair.emplace(args.x, args.y);
  for (const auto& png : opt::plot_run(args.run, pair, args.all_pairs, args.options)) {
    std::printf("%s\n", png.c_str());
  }
  return 0;
}

}  // namespace

void register_plot_command(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "PNG plots of an optimization run: fitness over evaluations, two parameters coloured by label");
  cmd->add_option("run", args->run, "run folder (holds history.jsonl); plots go to RUN/plots/")->required();
  cmd->add_option("--x", args->x, "parameter on the scatter's horizontal axis (with --y)");
  cmd->add_option("--y", args->y, "parameter on the scatter's vertical axis (with --x)");
  cmd->add_flag("--all-pairs", args->all_pairs, "a scatter for every pair of parameters");
  cmd->add_option("--width", args->options.width, "image width in pixels")->capture_default_str()->check(CLI::Range(200, 10000));
  cmd->add_option("--height", args->options.height, "image height in pixels")->capture_default_str()->check(CLI::Range(150, 10000));
  cmd->add_option("--from", args->options.from, "scatter: first evaluation shown (0-based)")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--to", args->options.to, "scatter: evaluations before this one (-1: to the end)")->capture_default_str();
  cmd->callback([args] {
    try {
      finish(run_plot(*args));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kicklab plot: %s\n", e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
