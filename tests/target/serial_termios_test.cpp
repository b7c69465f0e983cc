// The serial transport's line settings, read back: flight_sw's `--link serial:/dev/X@921600` goes
// through ParseLinkSpec -> OpenTransport -> OpenSerial, exactly what a real port on the target gets.
// Here the "port" is the slave of a pty pair; the settings are read back both through the transport's
// own descriptor and through the pty master (Linux answers a master's TCGETS with the slave's termios:
// an independent view of the device's settings, not of one descriptor). Built and run on the host and,
// in the arm64 build, under qemu-aarch64 (termios is translated by qemu-user).
//
// What a pty cannot show: it stores the baud rate but ignores it (bytes move at memory speed), has no
// UART FIFO, no framing or parity errors, no modem lines and no USB latency timer; a wrong baud rate
// or a bad cable shows only on a real port (docs/target.md, "On a real board").
#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "common/time/time.hpp"
#include "link/link_spec.hpp"
#include "link/transport.hpp"

using namespace fsvf;
using namespace fsvf::link;

namespace {

// What a raw 8N1 line at `speed` without flow control must look like; each mismatch named.
std::vector<std::string> RawLineMismatches(const termios& t, speed_t speed) {
  std::vector<std::string> bad;
  auto need = [&](bool ok, const char* what) {
    if (!ok) bad.emplace_back(what);
  };
  need(cfgetospeed(&t) == speed, "output speed");
  need(cfgetispeed(&t) == speed || cfgetispeed(&t) == 0, "input speed");  // 0: same as output (POSIX)
  need((t.c_cflag & CSIZE) == CS8, "CS8 (8 data bits)");
  need((t.c_cflag & PARENB) == 0, "no parity (PARENB clear)");
  need((t.c_cflag & CSTOPB) == 0, "one stop bit (CSTOPB clear)");
  need((t.c_cflag & CRTSCTS) == 0, "no RTS/CTS flow control");
  need((t.c_cflag & CREAD) != 0, "receiver on (CREAD)");
  need((t.c_iflag & (IXON | IXOFF | IXANY)) == 0, "no XON/XOFF flow control");
  need((t.c_iflag & (ICRNL | INLCR | IGNCR | ISTRIP | PARMRK | BRKINT)) == 0, "no input translation");
  need((t.c_oflag & OPOST) == 0, "no output processing (OPOST clear)");
  need((t.c_lflag & (ICANON | ECHO | ECHONL | ISIG | IEXTEN)) == 0, "non-canonical, no echo, no signals");
  return bad;
}

termios Get(int fd) {
  termios t{};
  REQUIRE(::tcgetattr(fd, &t) == 0);
  return t;
}

// Reads exactly want.size() bytes from `tr` within a second; returns what arrived.
std::vector<std::uint8_t> ReadAll(Transport& tr, std::size_t n) {
  std::vector<std::uint8_t> got;
  std::array<std::uint8_t, 512> buf{};
  for (int i = 0; i < 100 && got.size() < n; ++i) {
    const ReadResult r = tr.Read(buf, 10 * kNsPerMs);
    if (r.status == IoStatus::kOk) got.insert(got.end(), buf.begin(), buf.begin() + static_cast<long>(r.bytes));
  }
  return got;
}

}  // namespace

TEST_CASE("serial link spec on a pty: the device gets raw 8N1 at 921600 baud, no flow control, read back",
          "[target][serial][termios]") {
  PtyMaster m = CreatePtyPair();
  const LinkSpec spec = ParseLinkSpec("serial:" + m.slave_path + "@921600", Role::kFlightSw);
  REQUIRE(spec.kind == LinkKind::kSerial);
  REQUIRE(spec.baud == 921600);
  std::unique_ptr<Transport> t = OpenTransport(spec, nullptr);
  auto* serial = dynamic_cast<StreamTransport*>(t.get());
  REQUIRE(serial != nullptr);

  const termios via_port = Get(serial->Fd());
  const termios via_master = Get(m.transport->Fd());
  // Under qemu-user (the arm64 ctests; the toolchain's emulator sets FSVF_EMULATOR) the speed is not
  // ours to check: qemu 7.2 translates termios speeds only up to B460800 and hands the host B0 for
  // 921600 (measured, docs/target.md). Natively (host, a real board) the speed must read back.
  const bool emulated = std::getenv("FSVF_EMULATOR") != nullptr;
  for (const auto& [what, tio] : {std::pair{"transport fd", via_port}, std::pair{"pty master", via_master}}) {
    INFO("termios read back through the " << what);
    termios expect_speed = tio;
    if (emulated && cfgetospeed(&tio) == B0) {
      WARN("emulated: output speed reads back B0 (qemu-user termios translation stops at B460800)");
      cfsetospeed(&expect_speed, B921600);
      cfsetispeed(&expect_speed, B921600);
    }
    CHECK(RawLineMismatches(expect_speed, B921600).empty());
    CHECK(cfgetospeed(&expect_speed) == B921600);
  }
  // Non-blocking descriptor (the G&C task never blocks in write).
  CHECK((::fcntl(serial->Fd(), F_GETFL) & O_NONBLOCK) != 0);

  SECTION("every byte value crosses unchanged in both directions (no CR/LF, XON/XOFF, ^C or DEL handling)") {
    std::vector<std::uint8_t> all(256);
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint8_t>(i);
    REQUIRE(serial->Write(all) == WriteStatus::kSent);
    CHECK(ReadAll(*m.transport, all.size()) == all);
    std::vector<std::uint8_t> rev(all.rbegin(), all.rend());
    REQUIRE(m.transport->Write(rev) == WriteStatus::kSent);
    CHECK(ReadAll(*serial, rev.size()) == rev);
  }
}

TEST_CASE("the termios check rejects a line that was not configured (a cooked pty slave at its defaults)",
          "[target][serial][termios]") {
  // Proof that the check above can fail: the slave opened without OpenSerial keeps the line
  // discipline's defaults (canonical, echo, 38400 baud on Linux), every one of them a mismatch.
  PtyMaster m = CreatePtyPair();
  const int fd = ::open(m.slave_path.c_str(), O_RDWR | O_NOCTTY);
  REQUIRE(fd >= 0);
  termios t = Get(fd);
  // The pair was made raw on the master side (CreatePtyPair); restore a cooked line to test against.
  t.c_lflag |= ICANON | ECHO | ISIG;
  t.c_iflag |= ICRNL | IXON;
  t.c_oflag |= OPOST;
  cfsetospeed(&t, B38400);
  cfsetispeed(&t, B38400);
  REQUIRE(::tcsetattr(fd, TCSANOW, &t) == 0);
  const std::vector<std::string> bad = RawLineMismatches(Get(fd), B921600);
  ::close(fd);
  CHECK(bad.size() == 6);  // speed (out, in), XON/XOFF, input translation, OPOST, canonical/echo
  CHECK(std::find(bad.begin(), bad.end(), "output speed") != bad.end());
  CHECK(std::find(bad.begin(), bad.end(), "non-canonical, no echo, no signals") != bad.end());
}
