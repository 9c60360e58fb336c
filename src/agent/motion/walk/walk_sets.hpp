#pragma once
// The walk's parameter sets for one robot type, from data/params/walk/ (layered, walk_params.hpp):
//   initial.toml             the base set: names every key;
//   type<N>/initial.toml     the type's overrides of the base (optional);
//   <set>.toml               another set ("sprint", "positioning", ...): only the keys it changes from
//                            the type's initial set;
//   type<N>/<set>.toml       the type's overrides of that set (optional).
// So a set learned for one type lives in type<N>/<set>.toml and an optimizer's file is one more layer.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "agent/motion/walk/walk_params.hpp"

namespace kicklab::agent::walk {

// Set name -> parameters, "initial" always present.
using WalkSets = std::map<std::string, WalkParams, std::less<>>;

// data_dir/params/walk (KICKLAB_DATA_DIR/params/walk when empty).
std::filesystem::path walk_params_dir(const std::filesystem::path& data_dir = {});

// The files of `set` for `robot_type`, in layering order (only those that exist, initial.toml always).
std::vector<std::filesystem::path> walk_set_files(const std::string& set, int robot_type,
                                                  const std::filesystem::path& data_dir = {});

// Every set in data/params/walk/*.toml for the type, each with `extra` layered last (an optimizer's or a
// user's file: it then applies to every set). Throws WalkParamsError naming the file and key.
// `set_layers`: TOML text layered last on one named set only (set name -> text; an optimizer's candidate
// for the set it learns, named "<set> layer" in errors); a name that is not a set is a WalkParamsError.
WalkSets load_walk_sets(int robot_type, const std::filesystem::path& data_dir = {},
                        const std::vector<std::filesystem::path>& extra = {},
                        const std::map<std::string, std::string>& set_layers = {});

}  // namespace kicklab::agent::walk
