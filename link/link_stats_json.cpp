#include "link/link_stats_json.hpp"

#include <cstdio>

#include <fmt/format.h>

namespace fsvf::link {

nlohmann::json ToJson(const LinkStats& s) {
  return {{"frames_in", s.frames_in},
          {"frames_out", s.frames_out},
          {"bytes_in", s.bytes_in},
          {"bytes_out", s.bytes_out},
          {"crc_errors", s.crc_errors},
          {"bad_length", s.bad_length},
          {"bad_version", s.bad_version},
          {"unknown_id", s.unknown_id},
          {"bad_value", s.bad_value},
          {"resyncs", s.resyncs},
          {"bytes_discarded", s.bytes_discarded},
          {"sequence_gaps", s.sequence_gaps},
          {"frames_lost", s.frames_lost},
          {"sequence_resets", s.sequence_resets},
          {"frames_received", s.frames_received},
          {"frames_late", s.frames_late},
          {"frames_duplicate", s.frames_duplicate},
          {"frames_implausible", s.frames_implausible},
          {"drain_out_of_order", s.drain_out_of_order},
          {"drain_beyond_step", s.drain_beyond_step},
          {"handshake_replies", s.handshake_replies},
          {"frames_dropped_out", s.frames_dropped_out},
          {"write_errors", s.write_errors},
          {"read_errors", s.read_errors},
          {"foreign_datagrams", s.foreign_datagrams},
          {"frames_superseded", s.frames_superseded},
          {"drain_budget_hits", s.drain_budget_hits},
          {"peer_loss_events", s.peer_loss_events},
          {"peer_closed_events", s.peer_closed_events},
          {"max_interarrival_ms", NsToSeconds(s.max_interarrival_ns) * 1e3},
          {"max_queued_bytes", s.max_queued_bytes}};
}

std::string SummaryLine(const LinkStats& s) {
  return fmt::format(
      "link: {} frames in ({} superseded, {} late, {} lost), rejected: {} crc, {} length, {} version, {} id, "
      "{} value, {} duplicate, {} implausible sequence; {} resyncs, {} bytes discarded, {} foreign datagrams",
      s.frames_in, s.frames_superseded, s.frames_late, s.frames_lost, s.crc_errors, s.bad_length, s.bad_version,
      s.unknown_id, s.bad_value, s.frames_duplicate, s.frames_implausible, s.resyncs, s.bytes_discarded,
      s.foreign_datagrams);
}

nlohmann::json CloseRecording(LinkRecordWriter& w, const std::string& file, const char* process) {
  const bool ok = w.Close();
  if (!ok) std::fprintf(stderr, "%s: --record-link %s: write failed\n", process, file.c_str());
  return {{"file", file}, {"chunks", w.Chunks()}, {"bytes", w.Bytes()}, {"write_errors", w.Errors()}};
}

}  // namespace fsvf::link
