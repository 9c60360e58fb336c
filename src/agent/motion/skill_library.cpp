#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <numbers>
#include <sstream>

#include "agent/motion/skill.hpp"
#include "agent/motion/skill_expand.hpp"
#include "agent/motion/skill_parser.hpp"

namespace kicklab::agent {

using skill_detail::Reflection;
using skill_detail::SkillSource;

double Skill::duration() const {
  double d = 0.0;
  for (const auto& k : keyframes) d += k.wait;
  return d;
}

SkillLibrary::SkillLibrary(const robot::RobotModel& model, const Parameters& params)
    : model_(model), params_(params) {}

void SkillLibrary::add(SkillSource source) {
  for (const auto& s : sources_) {
    if (s.name == source.name) {
      throw SkillError(
          fmt::format("{}: skill '{}' defined twice (first at {})", source.where, source.name, s.where));
    }
  }
  skills_.push_back(skill_detail::expand(model_, source));
  sources_.push_back(std::move(source));
}

void SkillLibrary::load_text(std::string_view text, std::string_view origin) {
  for (auto& item : skill_detail::parse_skill_text(text, origin, model_, params_)) {
    if (auto* s = std::get_if<SkillSource>(&item)) {
      add(std::move(*s));
      continue;
    }
    const auto& r = std::get<Reflection>(item);
    const auto it =
        std::find_if(sources_.begin(), sources_.end(), [&](const auto& s) { return s.name == r.source; });
    if (it == sources_.end()) {
      throw SkillError(fmt::format("{}: REFLECTSKILL of unknown skill '{}'", r.source_where, r.source));
    }
    add(skill_detail::mirror(model_, *it, r.target, r.where));
  }
}

void SkillLibrary::load_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SkillError(fmt::format("{}: cannot read the skill file", file.string()));
  std::ostringstream text;
  text << in.rdbuf();
  load_text(text.str(), file.string());
}

void SkillLibrary::load_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw SkillError(fmt::format("{}: no such skill folder", dir.string()));
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".skl") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) load_file(f);
}

bool SkillLibrary::has(std::string_view name) const {
  return std::any_of(skills_.begin(), skills_.end(), [&](const Skill& s) { return s.name == name; });
}

const Skill& SkillLibrary::get(std::string_view name) const {
  for (const auto& s : skills_) {
    if (s.name == name) return s;
  }
  throw SkillError(fmt::format("unknown skill '{}' (known: {})", name, fmt::join(names(), ", ")));
}

std::vector<std::string> SkillLibrary::names() const {
  std::vector<std::string> out;
  for (const auto& s : skills_) out.push_back(s.name);
  std::sort(out.begin(), out.end());
  return out;
}

std::filesystem::path skills_dir(const std::filesystem::path& data_dir) {
  return (data_dir.empty() ? std::filesystem::path(KICKLAB_DATA_DIR) : data_dir) / "skills";
}

}  // namespace kicklab::agent
