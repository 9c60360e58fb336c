#include "opt/run/run_folder.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <system_error>

namespace kicklab::opt::run_folder {

namespace fs = std::filesystem;

void write_atomically(const fs::path& file, const std::string& text) {
  // Beside the file (same folder, so the rename stays on one file system), unique to this process.
  const fs::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw OptError(tmp.string() + ": cannot write (" + std::strerror(errno) + ")");
    out << text;
    out.flush();
    if (!out) throw OptError(tmp.string() + ": write failed");
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw OptError(file.string() + ": cannot replace (" + ec.message() + ")");
  }
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw OptError(file.string() + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json read_json(const fs::path& file) {
  try {
    return nlohmann::json::parse(read_text(file));
  } catch (const nlohmann::json::exception& e) {
    throw OptError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
}

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y%m%d-%H%M%S", &tm);
  return buffer;
}

nlohmann::json named(const SearchSpace& space, const std::vector<double>& x) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < space.size() && i < x.size(); ++i) j[space[i].name] = x[i];
  return j;
}

nlohmann::json history_line(long eval, const SearchSpace& space, const Evaluation& evaluation,
                            const std::vector<TrialRecord>& records, std::uint64_t run_seed,
                            const Verdict& verdict, double best_fitness, double time_s) {
  nlohmann::json trials = nlohmann::json::array();
  for (std::size_t t = 0; t < evaluation.outcomes.size(); ++t) {
    const TrialOutcome& o = evaluation.outcomes[t];
    const TrialRecord r = t < records.size() ? records[t] : TrialRecord{};
    trials.push_back({{"value", o.value},
                      {"success", o.success},
                      {"seed", trial_seed(run_seed, evaluation.candidate.id, static_cast<int>(t))},
                      {"worker", r.worker},
                      {"seconds", r.seconds},
                      {"attempts", r.attempts}});
  }
  nlohmann::json line;
  line["eval"] = eval;
  line["id"] = evaluation.candidate.id;
  line["x"] = named(space, evaluation.candidate.x);
  line["trials"] = std::move(trials);
  line["fitness"] = verdict.fitness;
  line["info"] = verdict.info;
  line["best_fitness"] = best_fitness;
  line["time_s"] = time_s;
  return line;
}

void truncate_history(const fs::path& file, long lines) {
  std::string text;
  if (fs::exists(file)) text = read_text(file);
  std::size_t end = 0;
  for (long n = 0; n < lines; ++n) {
    const std::size_t newline = text.find('\n', end);
    if (newline == std::string::npos) {
      throw OptError(file.string() + ": " + std::to_string(n) + " complete lines, but the checkpoint counts " +
                     std::to_string(lines) + " evaluations");
    }
    end = newline + 1;
  }
  if (end == text.size()) return;  // nothing beyond the checkpoint
  write_atomically(file, text.substr(0, end));
}

nlohmann::json to_json(const Checkpoint& c) {
  return {{"optimizer", c.optimizer},
          {"evaluations", c.evaluations},
          {"batches", c.batches},
          {"elapsed_s", c.elapsed_s},
          {"seed", c.seed}};
}

Checkpoint checkpoint_from_json(const nlohmann::json& j, const std::string& origin) {
  const auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key)) throw OptError(origin + ": missing key '" + key + "'");
    return j.at(key);
  };
  Checkpoint c;
  try {
    c.optimizer = need("optimizer");
    c.evaluations = need("evaluations").get<long>();
    c.batches = need("batches").get<long>();
    c.elapsed_s = need("elapsed_s").get<double>();
    c.seed = need("seed").get<std::uint64_t>();
  } catch (const nlohmann::json::exception& e) {
    throw OptError(origin + ": " + e.what());
  }
  if (c.evaluations < 0 || c.batches < 0) throw OptError(origin + ": negative counts");
  return c;
}

Checkpoint read_checkpoint(const fs::path& folder) {
  const fs::path file = folder / "checkpoint.json";
  if (!fs::exists(file)) throw OptError(folder.string() + ": no checkpoint.json (not a run folder, or no batch done)");
  return checkpoint_from_json(read_json(file), file.string());
}

}  // namespace kicklab::opt::run_folder
