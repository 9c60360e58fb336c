// The protocol's hot paths, once per agent and cycle: writing and parsing a full Nao perception, decoding a
// 22-hinge reply.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench/micro/sample_messages.hpp"
#include "protocol/action.hpp"
#include "protocol/perception.hpp"

namespace kicklab::bench {
namespace {

const std::string& perception_text() {
  static const std::string text = standing_nao_vision_perception();
  return text;
}

// PerceptionWriter over every item of the message, in its order, into a reused string (as the server does).
void BM_PerceptionWriterFullNao(benchmark::State& state) {
  const protocol::Perception p = protocol::parse_perception(perception_text());
  std::string out;
  out.reserve(4096);
  for (auto _ : state) {
    out.clear();
    protocol::PerceptionWriter w(out);
    std::size_t joint = 0;
    std::size_t force = 0;
    for (const auto kind : p.order) {
      switch (kind) {
        case protocol::PerceptKind::Time:
          w.time(*p.time);
          break;
        case protocol::PerceptKind::GameState:
          w.game_state(*p.game_state);
          break;
        case protocol::PerceptKind::Gyro:
          w.gyro(p.gyro->name, p.gyro->value);
          break;
        case protocol::PerceptKind::Accel:
          w.accel(p.accel->name, p.accel->value);
          break;
        case protocol::PerceptKind::Joint: {
          const auto& j = p.joints[joint++];
          w.joint(j.name, j.angle_deg);
          break;
        }
        case protocol::PerceptKind::Force: {
          const auto& f = p.forces[force++];
          w.force(f.name, f.center, f.force);
          break;
        }
        case protocol::PerceptKind::See:
          w.see(*p.see);
          break;
        case protocol::PerceptKind::Hear:
        case protocol::PerceptKind::Unknown:
          break;
      }
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(out.size()));
  state.counters["message_bytes"] = static_cast<double>(out.size());
}
BENCHMARK(BM_PerceptionWriterFullNao);

// parse_perception builds a fresh Perception each time (a tool's path).
void BM_ParsePerception(benchmark::State& state) {
  const std::string& text = perception_text();
  for (auto _ : state) {
    auto p = protocol::parse_perception(text);
    benchmark::DoNotOptimize(p);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_ParsePerception);

// PerceptionParser reuses its buffers from message to message (an agent's path).
void BM_PerceptionParserReused(benchmark::State& state) {
  const std::string& text = perception_text();
  protocol::PerceptionParser parser;
  for (auto _ : state) {
    const auto& p = parser.parse(text);
    benchmark::DoNotOptimize(&p);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_PerceptionParserReused);

// The server's decoding of one agent's reply: 22 hinge effectors and (syn).
void BM_DecodeAction22Hinges(benchmark::State& state) {
  const std::string text = all_hinges_reply();
  std::vector<protocol::ActionFault> faults;
  for (auto _ : state) {
    faults.clear();
    auto a = protocol::decode_action(text, faults);
    benchmark::DoNotOptimize(a);
  }
  if (!faults.empty()) state.SkipWithError("the 22-hinge reply decoded with faults");
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_DecodeAction22Hinges);

}  // namespace
}  // namespace kicklab::bench
