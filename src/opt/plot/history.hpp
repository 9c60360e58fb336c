#pragma once
// A run folder's history.jsonl read back for plots (format: src/opt/run/run.hpp). Only what plots need is
// required of a line: "x" (an object of numbers, the same names on every line) and "fitness" (a number,
// or null for a NaN). "eval" defaults to the line's index, "id" to "eval", "best_fitness" to the running
// maximum, and
// "info"."label" (BEST, EQUAL, WORST from the evolution) to none.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace kicklab::opt {

enum class Label { None, Best, Equal, Worst, Other };

struct HistoryRow {
  long eval = 0;
  std::uint64_t id = 0;   // the candidate's id ("id"; defaults to eval)
  std::vector<double> x;  // in History::names order
  double fitness = 0.0;   // NaN when the line has null
  double best_fitness = 0.0;
  Label label = Label::None;
};

struct History {
  std::vector<std::string> names;  // parameter names in the order of the first line
  std::vector<HistoryRow> rows;
  bool has_labels() const;
  // Index of a parameter; throws OptError listing the names when there is none of that name.
  std::size_t index_of(const std::string& name) const;
};

// Throws OptError "<file>:<line>: <what>" for a malformed line, "<file>: ..." for a missing or empty file.
History read_history(const std::filesystem::path& file);

// Puts the parameters in the order of `order` (the task's; history.jsonl's "x" objects are written with
// sorted keys). `order` may hold more names (a run that searched a subset of the task's parameters);
// does nothing unless it holds every one of the history's names.
void reorder(History& h, const std::vector<std::string>& order);

}  // namespace kicklab::opt
