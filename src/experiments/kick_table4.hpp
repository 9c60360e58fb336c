#pragma once
// Jouandeau & Hugel (2014), Table IV and Figs. 3-6, on kicklab's simulator: `kicklab experiment kick-table4`.
//
//   expert  the task file's initial values (Table II), no optimization;
//   C1      the six angles optimized, the toe offsets held at the expert's;
//   C2      xToe, zToe optimized from C1's result (its angles held at C1's best: `--from` C1's run);
//   C3      all eight optimized from the expert's;
// each class by the task file's optimizer (the evolution: Alg. 1 + pickOut generating with CLOP) for the same
// number of iterations (one iteration = one candidate with k trials), through the same run machinery as
// `kicklab optimize` (experiments/task_run.hpp; each class's run folder inside the experiment's), then M
// test kicks of each final parameter set with fresh seeds (the same M seeds for every class). Table IV:
// mean and sample standard deviation of the ball's final longitudinal and lateral position and distance
// over all M kicks (falls counted apart: a kick whose robot fell still moved the ball where it did).
//
// The experiment folder:
//   C1/ C2/ C3/        run folders (history.jsonl, summary.json, ..., plots/)
//   table4.csv         one row per class: ours and the paper's numbers
//   kicks.csv          every test kick: class, kick, seed, longitudinal, lateral, distance, fell, ...
//   results.json       {"rows": [...], "paper": [...], "wall_s", "params": {class: {name: value}}, ...}
//   fig3_c2_<x>_<y>_all.png, fig4_..._first100.png, fig5_..._last200.png (C2's toe offsets by label)
//   fig6_ball_positions.png (the test kicks' final ball positions, one colour per class)
// A folder that already holds an interrupted experiment is continued: finished classes are kept, an
// interrupted one resumes (its run folder's checkpoint), the test kicks are run again (same seeds).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/kick_task.hpp"

namespace kicklab::experiments {

struct KickTable4Options {
  std::filesystem::path task_file;  // default <data>/opt/tasks/kick_distance.toml
  long iterations = 1000;           // per class (the paper's ~1000 in 48 h)
  int trials = 0;                   // k per candidate; 0: the task file's
  int test_kicks = 50;              // per class, Fig. 6 / Table IV
  int jobs = 0;                     // local worker processes; 0: every core
  std::uint64_t seed = 1;
  std::filesystem::path out;        // default runs/kick-table4-<date>-<time>-s<seed>
  bool progress = true;             // class, iteration, rate, ETA, best on a terminal
  std::string command_line;
};

struct Stats {
  double mean = 0.0;
  double sd = 0.0;  // sample (n - 1); 0 for one value
};
Stats mean_sd(const std::vector<double>& values);

struct Table4Row {
  std::string name;  // "expert", "C1", "C2", "C3"
  Stats longitudinal;
  Stats lateral;
  Stats distance;
  double ratio_to_expert = 1.0;  // distance mean over the expert's
  long iterations = 0;           // 0 for the expert
  int trials = 0;                // k
  int falls = 0;                 // test kicks whose robot fell before the ball left
  int test_kicks = 0;
};

// The paper's Table IV (ratio: its distance over its expert's).
const std::vector<Table4Row>& paper_table4();

// The rows' statistics from their test kicks (ratio to the first row, the expert).
Table4Row table4_row(const std::string& name, const std::vector<tasks::KickDistanceResult>& kicks, long iterations,
                     int trials);
void set_ratios(std::vector<Table4Row>& rows);

// The text table: ours beside the paper's, mean +- sd, the ratio and the falls.
std::string format_table4(const std::vector<Table4Row>& rows);
std::string table4_csv(const std::vector<Table4Row>& rows);
nlohmann::json row_json(const Table4Row& row);
// {"rows": [...], "wall_s": ...}: what --json prints.
nlohmann::json table4_json(const std::vector<Table4Row>& rows, double wall_s);

struct KickTable4Result {
  std::vector<Table4Row> rows;  // empty when interrupted
  double wall_s = 0.0;
  std::filesystem::path folder;
  std::vector<std::filesystem::path> figures;
  bool interrupted = false;
};

// The experiment's task file (options.task_file or the default), checked: it has the classes C1, C2, C3
// and the kick-distance task. OptError naming the file otherwise.
std::filesystem::path kick_table4_task_file(const KickTable4Options& options);
opt::TaskFile load_kick_table4_task(const KickTable4Options& options);

// Throws opt::OptError for bad input (task file, classes) and failures (a test kick that throws).
KickTable4Result run_kick_table4(const KickTable4Options& options, const std::atomic<bool>& stop);

}  // namespace kicklab::experiments
