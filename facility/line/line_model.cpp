#include "facility/line/line_model.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace fsvf::line {

namespace {

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

double Number(const std::string& key, const std::string& value, double lo, double hi, bool lo_open) {
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(x) || errno == ERANGE) {
    throw std::invalid_argument(key + ": '" + value + "' is not a finite number");
  }
  if ((lo_open ? !(x > lo) : !(x >= lo)) || !(x < hi)) {
    std::ostringstream s;
    s << key << ": '" << value << "' must be in " << (lo_open ? "(" : "[") << lo << ", " << hi << ")";
    throw std::invalid_argument(s.str());
  }
  return x;
}

}  // namespace

LineParams ParseLineParams(const std::string& text) {
  LineParams p;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("'" + item + "': expected key=value");
    const std::string key = item.substr(0, eq);
    const std::string value = item.substr(eq + 1);
    if (key == "baud") {
      p.baud = Number(key, value, 0.0, 1e9, true);
    } else if (key == "ber") {
      p.ber = Number(key, value, 0.0, 1.0, false);
    } else if (key == "drop") {
      p.drop = Number(key, value, 0.0, 1.0, false);
    } else if (key == "latency_ms") {
      p.latency_s = Number(key, value, 0.0, 1e4, false) * 1e-3;
    } else if (key == "jitter_ms") {
      p.jitter_s = Number(key, value, 0.0, 1e4, false) * 1e-3;
    } else if (key == "queue_bytes") {
      const double q = Number(key, value, 1.0, 1e9, false);
      if (q != std::floor(q)) throw std::invalid_argument(key + ": '" + value + "' is not an integer");
      p.queue_bytes = static_cast<std::int64_t>(q);
    } else if (key == "seed") {
      const double s = Number(key, value, 0.0, 9e15, false);
      if (s != std::floor(s)) throw std::invalid_argument(key + ": '" + value + "' is not an integer");
      p.seed = static_cast<std::uint64_t>(s);
    } else {
      throw std::invalid_argument("unknown key '" + key +
                                  "' (baud, ber, drop, latency_ms, jitter_ms, queue_bytes, seed)");
    }
  }
  return p;
}

std::uint64_t LineRandom::Next() {
  // SplitMix64 (Steele, Lea, Flood 2014).
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::int64_t LineRandom::Geometric(double p) {
  if (!(p > 0.0)) return kNever;
  if (p >= 1.0) return 1;
  const double u = 1.0 - Uniform();  // (0, 1]
  const double k = std::floor(std::log(u) / std::log1p(-p));
  return k >= 9e18 ? kNever : static_cast<std::int64_t>(k) + 1;
}

LineDirection::LineDirection(const LineParams& p, std::uint64_t stream)
    : p_(p), byte_ns_(10.0 * 1e9 / p.baud), rng_(p.seed * 0x100000001b3ULL + stream) {
  bits_to_flip_ = rng_.Geometric(p_.ber);
  bytes_to_drop_ = rng_.Geometric(p_.drop);
}

void LineDirection::Corrupt(std::uint8_t& b) {
  // bits_to_flip_ counts data bits up to and including the next one to flip.
  std::int64_t left = 8;
  while (bits_to_flip_ <= left) {
    const std::int64_t bit = 8 - left + bits_to_flip_ - 1;
    b = static_cast<std::uint8_t>(b ^ (1U << bit));
    ++stats_.bits_flipped;
    left -= bits_to_flip_;
    bits_to_flip_ = rng_.Geometric(p_.ber);
  }
  if (bits_to_flip_ != kNever) bits_to_flip_ -= left;
}

void LineDirection::Push(TimeNs now, const std::vector<std::uint8_t>& bytes) {
  if (bytes.empty()) return;
  ++stats_.chunks_in;
  const double now_ns = static_cast<double>(now);
  const double extra_ns = (p_.latency_s + (p_.jitter_s > 0.0 ? rng_.Uniform() * p_.jitter_s : 0.0)) * 1e9;
  Byte* last = nullptr;
  bool queued = false;
  for (std::uint8_t b : bytes) {
    ++stats_.bytes_in;
    const double waiting_ns = std::max(0.0, tx_free_ns_ - now_ns);
    const auto depth = static_cast<std::int64_t>(std::ceil(waiting_ns / byte_ns_ - 1e-9));
    stats_.queue_depth_max = std::max(stats_.queue_depth_max, depth);
    if (depth >= p_.queue_bytes) {
      ++stats_.bytes_overflow;
      continue;
    }
    const double start_ns = std::max(now_ns, tx_free_ns_);
    if (!queued) {  // the chunk's queue delay: until its first byte goes out
      queued = true;
      const double delay_s = (start_ns - now_ns) * 1e-9;
      stats_.queue_delay_max_s = std::max(stats_.queue_delay_max_s, delay_s);
      stats_.queue_delay_sum_s += delay_s;
      ++stats_.chunks_queued;
    }
    tx_free_ns_ = start_ns + byte_ns_;
    if (bytes_to_drop_ != kNever && --bytes_to_drop_ == 0) {
      bytes_to_drop_ = rng_.Geometric(p_.drop);
      ++stats_.bytes_dropped;
      continue;
    }
    Corrupt(b);
    const TimeNs arrival = std::max(last_arrival_, static_cast<TimeNs>(std::llround(tx_free_ns_ + extra_ns)));
    last_arrival_ = arrival;
    on_line_.push_back({arrival, b, false});
    last = &on_line_.back();
  }
  if (last != nullptr) last->last_of_chunk = true;
}

std::vector<std::uint8_t> LineDirection::PopBytes(TimeNs now) {
  std::vector<std::uint8_t> out;
  while (!on_line_.empty() && on_line_.front().arrival <= now) {
    out.push_back(on_line_.front().value);
    on_line_.pop_front();
  }
  stats_.bytes_out += static_cast<std::int64_t>(out.size());
  return out;
}

std::vector<std::vector<std::uint8_t>> LineDirection::PopChunks(TimeNs now) {
  std::vector<std::vector<std::uint8_t>> out;
  while (!on_line_.empty() && on_line_.front().arrival <= now) {
    const Byte b = on_line_.front();
    on_line_.pop_front();
    partial_.push_back(b.value);
    if (b.last_of_chunk) {  // delivered with its last byte: until then the datagram is on the line
      stats_.bytes_out += static_cast<std::int64_t>(partial_.size());
      out.push_back(std::move(partial_));
      partial_.clear();
    }
  }
  return out;
}

std::optional<TimeNs> LineDirection::NextArrival(bool chunks) const {
  for (const Byte& b : on_line_) {
    if (!chunks || b.last_of_chunk) return b.arrival;
  }
  return std::nullopt;
}

}  // namespace fsvf::line
