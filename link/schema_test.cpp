// Field tables: completeness, schema hash sensitivity, handshake verdicts.
#include <algorithm>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "link/handshake.hpp"
#include "link/schema.hpp"

using namespace fsvf;
using namespace fsvf::link;

namespace {

// A mutable copy of a table, to test what the hash sees.
struct TableCopy {
  std::vector<FieldDesc> fields;
  MessageDesc desc;
  explicit TableCopy(const MessageDesc& m) : fields(m.fields.begin(), m.fields.end()), desc(m) {
    desc.fields = fields;
  }
};

}  // namespace

TEST_CASE("field tables cover every member; a stale table is detected at compile time",
          "[link][schema]") {
  STATIC_REQUIRE(CheckTable<msg::SensorFrame>(kSensorFrameFields));
  // The same table without its last entry, or with two entries swapped, is rejected.
  constexpr FieldDesc kTruncated[] = {kActuatorCommandFields[0], kActuatorCommandFields[1],
                                      kActuatorCommandFields[2], kActuatorCommandFields[3],
                                      kActuatorCommandFields[4], kActuatorCommandFields[5],
                                      kActuatorCommandFields[6], kActuatorCommandFields[7]};
  STATIC_REQUIRE_FALSE(CheckTable<msg::ActuatorCommand>(kTruncated));
  constexpr FieldDesc kSwapped[] = {kHandshakeFields[0], kHandshakeFields[2], kHandshakeFields[1],
                                    kHandshakeFields[3], kHandshakeFields[4], kHandshakeFields[5],
                                    kHandshakeFields[6], kHandshakeFields[7]};
  STATIC_REQUIRE_FALSE(CheckTable<msg::Handshake>(kSwapped));
  // Independent of the table: the wire sizes from the struct definitions counted by hand.
  CHECK(PayloadSize(DescOf<msg::SensorFrame>()) == 8 + 18 * 8 + 4 + 4);
  CHECK(PayloadSize(DescOf<msg::ActuatorCommand>()) == 8 + 4 * 8 + 4 + 4);
  CHECK(PayloadSize(DescOf<msg::Handshake>()) == 8 + 3 * 4 + 4 + 4 + 4);
}

TEST_CASE("the schema hash changes with any name, type, count, order, unit, version or id",
          "[link][schema]") {
  const MessageDesc base = DescOf<msg::SensorFrame>();
  const std::uint32_t h0 = MessageHash(base);
  const std::uint32_t s0 = SchemaHash();
  std::vector<std::uint32_t> seen = {h0};
  auto expect_new = [&](const MessageDesc& m, const char* what) {
    INFO(what << ": " << CanonicalSchema(m));
    const std::uint32_t h = MessageHash(m);
    CHECK(std::find(seen.begin(), seen.end(), h) == seen.end());
    seen.push_back(h);
    std::array<MessageDesc, 3> all = kMessages;
    all[0] = m;
    CHECK(SchemaHash(all) != s0);
  };
  { TableCopy t(base); t.fields[5].name = "mass_estimate_kg"; expect_new(t.desc, "renamed"); }
  { TableCopy t(base); t.fields[14].type = FieldType::kI8; expect_new(t.desc, "retyped"); }
  { TableCopy t(base); t.fields[1].count = 2; expect_new(t.desc, "count"); }
  { TableCopy t(base); std::swap(t.fields[6], t.fields[7]); expect_new(t.desc, "reordered"); }
  { TableCopy t(base); t.fields[1].unit = "ft"; expect_new(t.desc, "unit"); }
  { TableCopy t(base); t.desc.version = 2; expect_new(t.desc, "version"); }
  { TableCopy t(base); t.desc.id = msg::MsgId::kHandshake; expect_new(t.desc, "id"); }
  { TableCopy t(base); t.fields.pop_back(); t.desc.fields = t.fields; expect_new(t.desc, "removed"); }
  // What is documentation only does not break compatibility.
  { TableCopy t(base); t.fields[1].meaning = "reworded"; CHECK(MessageHash(t.desc) == h0); }
  CHECK(CanonicalSchema(base).starts_with("SensorFrame v1 id 1: t_ns:i64[1]:ns; r_I_m:f64[3]:m;"));
  CHECK(MessageHash(DescOf<msg::ActuatorCommand>()) != h0);
}

TEST_CASE("handshake agrees between a simulator and a flight software built alike", "[link][handshake]") {
  HandshakeParams a{.role = Role::kVehicleSim};
  HandshakeParams b{.role = Role::kFlightSw};
  HandshakeMachine sim(a);
  HandshakeMachine fsw(b);
  msg::Handshake out;
  // The simulator's first Handshake is lost; the flight software's first one arrives.
  REQUIRE(sim.Step(0, out));
  REQUIRE(fsw.Step(0, out));
  sim.OnPeer(out, 1);
  CHECK(sim.State() == HandshakeState::kAgreed);
  CHECK(out.reserved[0] == 0);
  // The simulator answers once (with ack), which completes the flight software.
  REQUIRE(sim.Step(2, out));
  CHECK(out.reserved[0] == 1);
  fsw.OnPeer(out, 3);
  CHECK(fsw.State() == HandshakeState::kAgreed);
  // The ack means no answer back: no ping-pong between two agreed sides.
  CHECK_FALSE(fsw.Step(4, out));
  CHECK_FALSE(sim.Step(200 * kNsPerMs, out));
  CHECK(sim.Reason().empty());
}

TEST_CASE("handshake mismatch refuses and says which message differs", "[link][handshake]") {
  HandshakeParams a{.role = Role::kVehicleSim};
  HandshakeParams b{.role = Role::kFlightSw};
  msg::Handshake peer = MakeHandshake(b, 0);

  SECTION("ActuatorCommand built from another definition") {
    TableCopy t(DescOf<msg::ActuatorCommand>());
    t.fields[1].unit = "kN";
    peer.actuator_command_hash = MessageHash(t.desc);
    std::array<MessageDesc, 3> all = kMessages;
    all[1] = t.desc;
    peer.schema_hash = SchemaHash(all);
    HandshakeMachine sim(a);
    sim.OnPeer(peer, 0);
    CHECK(sim.State() == HandshakeState::kRefused);
    CHECK_THAT(sim.Reason(), Catch::Contains("ActuatorCommand layout differs"));
    CHECK_THAT(sim.Reason(), !Catch::Contains("SensorFrame"));
  }
  SECTION("SensorFrame differs") {
    peer.sensor_frame_hash ^= 1;
    peer.schema_hash ^= 1;
    HandshakeMachine sim(a);
    sim.OnPeer(peer, 0);
    CHECK_THAT(sim.Reason(), Catch::Contains("SensorFrame layout differs"));
  }
  SECTION("only the Handshake layout or frame version differs") {
    peer.schema_hash ^= 1;
    HandshakeMachine sim(a);
    sim.OnPeer(peer, 0);
    CHECK_THAT(sim.Reason(), Catch::Contains("Handshake layout or frame version differs"));
  }
  SECTION("same role, other mode, other period") {
    HandshakeParams c{.role = Role::kVehicleSim, .mode = RunMode::kRealtime, .period_ns = 5'000'000};
    HandshakeMachine sim(a);
    sim.OnPeer(MakeHandshake(c, 0), 0);
    CHECK(sim.State() == HandshakeState::kRefused);
    CHECK_THAT(sim.Reason(), Catch::Contains("same role (vehicle_sim)"));
    CHECK_THAT(sim.Reason(), Catch::Contains("run mode differs (local lockstep, peer realtime)"));
    CHECK_THAT(sim.Reason(), Catch::Contains("G&C period differs"));
  }
}

TEST_CASE("handshake resends until the peer answers, then times out", "[link][handshake]") {
  HandshakeParams a{.resend_interval_ns = 100 * kNsPerMs, .timeout_ns = kNsPerSecond};
  HandshakeMachine sim(a);
  msg::Handshake out;
  int sent = 0;
  for (TimeNs t = 0; t < 2 * kNsPerSecond; t += kNsPerMs) sent += sim.Step(t, out) ? 1 : 0;
  CHECK(sent == 10);  // t = 0, 100, ..., 900 ms
  CHECK(sim.State() == HandshakeState::kTimedOut);
  CHECK_THAT(sim.Reason(), Catch::Contains("no handshake from the peer within 1.000 s"));
}
