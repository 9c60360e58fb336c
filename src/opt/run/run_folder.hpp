#pragma once
// The run folder's files (run.hpp describes them): atomic whole-file writes, the history's JSON lines and
// the checkpoint, kept apart from the loop so that resume and the tests read them the same way.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "opt/evaluator.hpp"
#include "opt/optimizer.hpp"
#include "opt/space.hpp"

namespace kicklab::opt::run_folder {

// Writes `text` to `file` so that a reader (or a crash) sees the old or the new file, never a part: the
// text goes to a file beside it, which is then renamed over it. Throws OptError naming the file.
void write_atomically(const std::filesystem::path& file, const std::string& text);
// The whole file; OptError naming it when it cannot be read.
std::string read_text(const std::filesystem::path& file);
// The file parsed as JSON; OptError naming it (and the parser's message) otherwise.
nlohmann::json read_json(const std::filesystem::path& file);

// The local date and time as run folders name it: "20261222-053000".
std::string timestamp();

// {"<name>": value, ...} in the space's order.
nlohmann::json named(const SearchSpace& space, const std::vector<double>& x);

// One history line (without the newline): see run.hpp for the keys.
nlohmann::json history_line(long eval, const SearchSpace& space, const Evaluation& evaluation,
                            const std::vector<TrialRecord>& records, std::uint64_t run_seed,
                            const Verdict& verdict, double best_fitness, double time_s);

// Keeps the first `lines` complete lines of history.jsonl and drops the rest (a crash between the history's
// append and the checkpoint's rename, or a partly written line). OptError when the file holds fewer.
void truncate_history(const std::filesystem::path& file, long lines);

struct Checkpoint {
  nlohmann::json optimizer;
  long evaluations = 0;
  long batches = 0;
  double elapsed_s = 0.0;
  std::uint64_t seed = 0;
};
nlohmann::json to_json(const Checkpoint& c);
// OptError naming the file and the missing or bad key.
Checkpoint checkpoint_from_json(const nlohmann::json& j, const std::string& origin);
Checkpoint read_checkpoint(const std::filesystem::path& folder);

}  // namespace kicklab::opt::run_folder
