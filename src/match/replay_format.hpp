#pragma once
// kicklab's replay file: the monitor stream exactly as a monitor receives it (rcssserver3d.md 7.2: a full
// RSG state first, then RDS updates every monitor step, full states again when the scene changes), one
// message per line terminated by '\n' and without the 4-byte length prefix, the layout of rcssserver3d's
// sparkmonitor.log that RoboViz's log player reads; gzip-compressed (RoboViz opens .gz logs directly).
// Written deterministically (gzip header without a time stamp), so the same seed and teams give the same
// bytes.
#include <string_view>

namespace kicklab::match {

inline constexpr std::string_view kReplayExtension = ".log.gz";

}  // namespace kicklab::match
