// libFuzzer target over everything that reads bytes from a client or a recording: the S-expression reader,
// decode_action, decode_trainer, parse_perception, the monitor decoder and the frame decoder. Besides "no
// crash, no sanitizer report", it checks invariants that must hold for any input:
// - decoding what write_* printed from a decoded value gives no fault and prints the same text again;
// - the reader keeps only complete expressions, each inside the message, and its faults lie in the message.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/action.hpp"
#include "protocol/framing.hpp"
#include "protocol/monitor_decoder.hpp"
#include "protocol/perception.hpp"
#include "protocol/trainer.hpp"
#include "sexp/reader.hpp"
#include "sexp/recovering_reader.hpp"

namespace kp = kicklab::protocol;
namespace ks = kicklab::sexp;

namespace {

[[noreturn]] void violated(const char* what, std::string_view detail) {
  std::fprintf(stderr, "invariant violated: %s: %.*s\n", what, static_cast<int>(detail.size()),
               detail.data());
  std::abort();
}

void check_reader(std::string_view text) {
  ks::Document doc;
  const ks::Error e = doc.parse(text);
  if (e && e.offset > text.size()) violated("reader error offset past the end", text);
  std::size_t roots = 0;
  for (const ks::Value& v : doc.roots()) {
    ++roots;
    if (v.end_offset() > text.size() || v.offset() >= v.end_offset())
      violated("root outside the message", text);
    if (v.is_list() && (text[v.offset()] != '(' || text[v.end_offset() - 1] != ')'))
      violated("list not delimited by parentheses", text);
  }
  if (roots != doc.root_count()) violated("root count", text);
  std::size_t faults = 0;
  ks::for_each_expression(
      text, doc,
      [&](const ks::Value& v, std::size_t base) {
        if (base + v.end_offset() > text.size()) violated("recovered expression outside the message", text);
      },
      [&](std::size_t offset, std::string_view) {
        if (offset > text.size()) violated("recovery fault offset past the end", text);
        ++faults;
      });
  if (faults > ks::kMaxFaultsPerMessage + 1) violated("too many faults reported", text);
}

void check_action(std::string_view text) {
  std::vector<kp::ActionFault> faults;
  const kp::Action a = kp::decode_action(text, faults);
  for (const auto& f : faults)
    if (f.offset > text.size()) violated("action fault offset past the end", text);
  const std::string written = kp::write_action(a);
  std::vector<kp::ActionFault> again;
  const kp::Action b = kp::decode_action(written, again);
  if (!again.empty()) violated("written action does not decode cleanly", written);
  if (kp::write_action(b) != written) violated("action round trip", written);
}

void check_trainer(std::string_view text) {
  std::vector<kp::ActionFault> faults;
  const auto cmds = kp::decode_trainer(text, faults);
  for (const auto& f : faults)
    if (f.offset > text.size()) violated("trainer fault offset past the end", text);
  for (const auto& c : cmds) {
    const std::string written = kp::write_trainer(c);
    std::vector<kp::ActionFault> again;
    const auto back = kp::decode_trainer(written, again);
    if (!again.empty() || back.size() != 1)
      violated("written trainer command does not decode cleanly", written);
    if (kp::write_trainer(back[0]) != written) violated("trainer round trip", written);
  }
}

void check_perception(std::string_view text) {
  kp::Perception p;
  try {
    p = kp::parse_perception(text);
  } catch (const kp::ParseError& e) {
    if (e.offset() > text.size()) violated("perception error offset past the end", text);
    return;
  }
  // Written text is canonical: parsing and writing it again changes nothing.
  const std::string written = kp::write_perception(p);
  try {
    if (kp::write_perception(kp::parse_perception(written)) != written)
      violated("perception round trip", written);
  } catch (const kp::ParseError&) {
    violated("written perception does not parse", written);
  }
}

void check_monitor(std::string_view text) {
  // Lines are successive messages of one stream.
  kp::MonitorDecoder d;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    try {
      d.apply(text.substr(start, end - start));
    } catch (const kp::ParseError&) {
    }
    if (d.has_full_state()) {
      (void)d.ball_position();
      for (const auto& a : d.agents())
        if (a.node < 0 || static_cast<std::size_t>(a.node) >= d.nodes().size()) violated("agent node", text);
    }
    start = end + 1;
  }
}

void check_frames(const std::uint8_t* data, std::size_t size) {
  // The first byte picks a chunk size, so frames arrive split at every kind of boundary.
  if (size == 0) return;
  const std::size_t chunk = 1 + data[0] % 16;
  kp::FrameDecoder d;
  std::string payload;
  std::size_t taken = 0;
  for (std::size_t i = 1; i < size; i += chunk) {
    const std::size_t n = std::min(chunk, size - i);
    d.feed(reinterpret_cast<const char*>(data + i), n);
    for (;;) {
      const auto s = d.next(payload);
      if (s != kp::FrameDecoder::Status::Frame) break;
      if (payload.size() > kp::kMaxFrameLength) violated("frame over the limit", "");
      taken += 4 + payload.size();
      std::vector<kp::ActionFault> faults;
      (void)kp::decode_action(payload, faults);
    }
  }
  if (!d.bad_length() && taken + d.buffered() != size - 1) violated("frame bytes lost", "");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  check_reader(text);
  check_action(text);
  check_trainer(text);
  check_perception(text);
  check_monitor(text);
  check_frames(data, size);
  return 0;
}
