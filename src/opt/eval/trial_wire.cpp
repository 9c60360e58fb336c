#include "opt/eval/trial_wire.hpp"

#include <chrono>
#include <cstring>
#include <exception>

#include "opt/space.hpp"

namespace kicklab::opt::wire {

namespace {

enum class Kind : std::uint8_t { job = 1, reply = 2 };

class Writer {
 public:
  template <typename T>
  void put(const T& value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out_.append(bytes, sizeof(T));
  }
  void put_string(const std::string& text) {
    put(static_cast<std::uint32_t>(text.size()));
    out_.append(text);
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::string get_string() {
    const auto size = get<std::uint32_t>();
    need(size);
    std::string text(bytes_.substr(at_, size));
    at_ += size;
    return text;
  }
  void expect_end() const {
    if (at_ != bytes_.size()) throw OptError("evaluator message: " + std::to_string(bytes_.size() - at_) +
                                             " trailing bytes");
  }

 private:
  void need(std::size_t n) const {
    if (bytes_.size() - at_ < n) throw OptError("evaluator message: truncated");
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
};

void expect_kind(Reader& reader, Kind kind) {
  if (reader.get<std::uint8_t>() != static_cast<std::uint8_t>(kind))
    throw OptError("evaluator message: wrong kind");
}

}  // namespace

std::string encode(const TrialJob& job) {
  Writer w;
  w.put(static_cast<std::uint8_t>(Kind::job));
  w.put(job.ticket);
  w.put(job.seed);
  w.put(static_cast<std::uint32_t>(job.x.size()));
  for (double v : job.x) w.put(v);
  w.put_string(job.context);
  return w.take();
}

std::string encode(const TrialReply& reply) {
  Writer w;
  w.put(static_cast<std::uint8_t>(Kind::reply));
  w.put(reply.ticket);
  w.put(static_cast<std::uint8_t>(reply.ok));
  w.put(reply.outcome.value);
  w.put(static_cast<std::uint8_t>(reply.outcome.success));
  w.put(reply.seconds);
  w.put_string(reply.error);
  return w.take();
}

TrialJob decode_job(std::string_view bytes) {
  Reader r(bytes);
  expect_kind(r, Kind::job);
  TrialJob job;
  job.ticket = r.get<std::uint64_t>();
  job.seed = r.get<std::uint64_t>();
  const auto n = r.get<std::uint32_t>();
  if (n > bytes.size() / sizeof(double)) throw OptError("evaluator message: truncated");
  job.x.resize(n);
  for (auto& v : job.x) v = r.get<double>();
  job.context = r.get_string();
  r.expect_end();
  return job;
}

TrialReply decode_reply(std::string_view bytes) {
  Reader r(bytes);
  expect_kind(r, Kind::reply);
  TrialReply reply;
  reply.ticket = r.get<std::uint64_t>();
  reply.ok = r.get<std::uint8_t>() != 0;
  reply.outcome.value = r.get<double>();
  reply.outcome.success = r.get<std::uint8_t>() != 0;
  reply.seconds = r.get<double>();
  reply.error = r.get_string();
  r.expect_end();
  return reply;
}

TrialReply run_job(const TrialFunction& trial, const TrialJob& job) {
  return run_job(ignoring_context(trial), job);
}

TrialReply run_job(const ContextTrialFunction& trial, const TrialJob& job) {
  TrialReply reply;
  reply.ticket = job.ticket;
  const auto start = std::chrono::steady_clock::now();
  try {
    reply.outcome = trial(job.context, job.x, job.seed);
  } catch (const std::exception& e) {
    reply.ok = false;
    reply.error = e.what();
  } catch (...) {
    reply.ok = false;
    reply.error = "unknown exception";
  }
  reply.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return reply;
}

}  // namespace kicklab::opt::wire
