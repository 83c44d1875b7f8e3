// The StageLink device code (firmware/stagelink) built for the host: CRC, frames, parser, handshake,
// drive application, watchdog, e-stop, limit switches, and random byte streams.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

extern "C" {
#include "stagelink_device.h"
#include "stagelink_frame.h"
#include "stagelink_hal.h"
}

namespace {

using Bytes = std::vector<uint8_t>;

// A board that records what the device writes and transmits.
struct FakeBoard {
  Bytes tx;
  std::array<int16_t, 3> mv{};
  int enable = 0;
  int writes = 0;
  uint32_t time_us = 0;
  std::array<int32_t, 3> counts{};
  uint8_t inputs = 0;
  stagelink_hal hal{};

  FakeBoard() {
    hal.ctx = this;
    hal.time_us = [](void* c) { return static_cast<FakeBoard*>(c)->time_us; };
    hal.read_encoders = [](void* c, int32_t out[3]) {
      std::memcpy(out, static_cast<FakeBoard*>(c)->counts.data(), 3 * sizeof(int32_t));
    };
    hal.read_inputs = [](void* c) { return static_cast<FakeBoard*>(c)->inputs; };
    hal.write_drive = [](void* c, const int16_t m[3], int en) {
      auto* b = static_cast<FakeBoard*>(c);
      std::memcpy(b->mv.data(), m, 3 * sizeof(int16_t));
      b->enable = en;
      ++b->writes;
    };
    hal.transmit = [](void* c, const uint8_t* bytes, size_t n) {
      auto* b = static_cast<FakeBoard*>(c);
      b->tx.insert(b->tx.end(), bytes, bytes + n);
    };
  }

  // Frames the device sent since the last call.
  std::vector<stagelink_frame> received() {
    std::vector<stagelink_frame> frames;
    stagelink_frame f;
    for (uint8_t byte : tx) {
      if (stagelink_parser_push(&host_parser, byte, &f)) frames.push_back(f);
    }
    tx.clear();
    return frames;
  }
  stagelink_parser host_parser = [] {
    stagelink_parser p;
    stagelink_parser_init(&p);
    return p;
  }();
};

stagelink_info boardInfo() {
  stagelink_info info{};
  info.device_id = 0xC0FFEE01u;
  info.axes = 3;
  info.missed_reply_limit = 0;  // the default, 3
  info.control_period_us = 1000;
  for (int a = 0; a < 3; ++a) {
    info.counts_per_rev[a] = 10000u * static_cast<uint32_t>(a + 1);
    info.travel_min_counts[a] = -500000 - a;
    info.travel_max_counts[a] = 500000 + a;
  }
  info.voltage_min_mv = -10000;
  info.voltage_max_mv = 10000;
  return info;
}

Bytes hello(uint16_t version, uint16_t seq = 7) {
  Bytes out(STAGELINK_MAX_FRAME);
  stagelink_hello m{version};
  out.resize(stagelink_build_hello(out.data(), out.size(), seq, &m));
  return out;
}

Bytes drive(uint16_t answered, int16_t x, int16_t y, int16_t t, uint8_t flags = STAGELINK_DRIVE_ENABLE,
            uint16_t seq = 0) {
  Bytes out(STAGELINK_MAX_FRAME);
  stagelink_drive m{answered, {x, y, t}, flags};
  out.resize(stagelink_build_drive(out.data(), out.size(), seq, &m));
  return out;
}

Bytes clearFault(uint16_t mask) {
  Bytes out(STAGELINK_MAX_FRAME);
  stagelink_clear_fault m{mask};
  out.resize(stagelink_build_clear_fault(out.data(), out.size(), 0, &m));
  return out;
}

std::vector<stagelink_frame> parseAll(const Bytes& bytes, stagelink_parser& p) {
  std::vector<stagelink_frame> frames;
  stagelink_frame f;
  for (uint8_t b : bytes) {
    if (stagelink_parser_push(&p, b, &f)) frames.push_back(f);
  }
  return frames;
}

class StageLinkDevice : public ::testing::Test {
 protected:
  void SetUp() override {
    const stagelink_info info = boardInfo();
    stagelink_device_init(&dev, &board.hal, &info);
  }
  void send(const Bytes& bytes) {
    for (uint8_t b : bytes) stagelink_device_rx_byte(&dev, b);
  }
  // One period: the board advances its clock, the device ticks; returns the ENCODER it sent.
  stagelink_encoder tick() {
    board.time_us += 1000;
    stagelink_device_tick_hal(&dev);
    auto frames = board.received();
    EXPECT_EQ(frames.size(), 1u);
    stagelink_encoder e{};
    if (!frames.empty()) {
      EXPECT_EQ(frames.back().type, STAGELINK_TYPE_ENCODER);
      last_seq = frames.back().seq;
      stagelink_decode_encoder(frames.back().payload, &e);
    }
    return e;
  }
  void handshake() {
    send(hello(STAGELINK_PROTOCOL_VERSION));
    ASSERT_EQ(board.received().size(), 1u);
    ASSERT_EQ(dev.state, STAGELINK_STATE_STREAMING);
  }

  FakeBoard board;
  stagelink_device dev{};
  uint16_t last_seq = 0;
};

TEST(StageLinkFrame, Crc16CcittFalseCheckValue) {
  const char* check = "123456789";
  EXPECT_EQ(stagelink_crc16(STAGELINK_CRC_INIT, reinterpret_cast<const uint8_t*>(check), 9), 0x29B1);
  EXPECT_EQ(stagelink_crc16(STAGELINK_CRC_INIT, nullptr, 0), 0xFFFF);
  const uint16_t first = stagelink_crc16(STAGELINK_CRC_INIT, reinterpret_cast<const uint8_t*>(check), 4);
  EXPECT_EQ(stagelink_crc16(first, reinterpret_cast<const uint8_t*>(check) + 4, 5), 0x29B1);
}

// The byte examples of docs/stagelink.md.
TEST(StageLinkFrame, BytesMatchTheSpecification) {
  EXPECT_EQ(hello(1, 0), (Bytes{0xA5, 0x01, 0x02, 0x00, 0x00, 0x01, 0x00, 0x02, 0x3C}));
  EXPECT_EQ(
      drive(0x0304, 1000, -1000, 0, STAGELINK_DRIVE_ENABLE, 0x0102),
      (Bytes{0xA5, 0x02, 0x0A, 0x02, 0x01, 0x04, 0x03, 0xE8, 0x03, 0x18, 0xFC, 0x00, 0x00, 0x01, 0x00, 0x0D, 0xA6}));
}

TEST(StageLinkFrame, EveryFrameRoundTrips) {
  stagelink_parser p;
  stagelink_parser_init(&p);
  uint8_t buf[STAGELINK_MAX_FRAME];

  const stagelink_info info = boardInfo();
  Bytes stream(buf, buf + stagelink_build_info(buf, sizeof buf, 11, &info));
  stagelink_encoder enc{0xFFFFFFF0u, {INT32_MIN, -1, INT32_MAX}, 0x1FFF, 0xBEEF, 65535, 3, 2, 255};
  stream.insert(stream.end(), buf, buf + stagelink_build_encoder(buf, sizeof buf, 0xFFFF, &enc));
  Bytes d = drive(42, INT16_MIN, INT16_MAX, -1, STAGELINK_DRIVE_ENABLE | STAGELINK_DRIVE_ESTOP, 43);
  stream.insert(stream.end(), d.begin(), d.end());
  Bytes c = clearFault(STAGELINK_ST_FAULT_MASK);
  stream.insert(stream.end(), c.begin(), c.end());
  stream.insert(stream.end(), buf, buf + stagelink_build_stop(buf, sizeof buf, 9));

  const auto frames = parseAll(stream, p);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(p.crc_errors + p.framing_errors + p.bytes_discarded, 0u);

  stagelink_info i2{};
  EXPECT_EQ(frames[0].type, STAGELINK_TYPE_INFO);
  EXPECT_EQ(frames[0].seq, 11);
  stagelink_decode_info(frames[0].payload, &i2);
  EXPECT_EQ(i2.device_id, info.device_id);
  EXPECT_EQ(i2.axes, 3);
  EXPECT_EQ(i2.control_period_us, 1000u);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(i2.counts_per_rev[a], info.counts_per_rev[a]);
    EXPECT_EQ(i2.travel_min_counts[a], info.travel_min_counts[a]);
    EXPECT_EQ(i2.travel_max_counts[a], info.travel_max_counts[a]);
  }
  EXPECT_EQ(i2.voltage_min_mv, -10000);
  EXPECT_EQ(i2.voltage_max_mv, 10000);

  stagelink_encoder e2{};
  EXPECT_EQ(frames[1].seq, 0xFFFF);
  stagelink_decode_encoder(frames[1].payload, &e2);
  EXPECT_EQ(e2.device_time_us, enc.device_time_us);
  EXPECT_EQ(e2.counts[0], INT32_MIN);
  EXPECT_EQ(e2.counts[1], -1);
  EXPECT_EQ(e2.counts[2], INT32_MAX);
  EXPECT_EQ(e2.status, 0x1FFF);
  EXPECT_EQ(e2.applied_seq, 0xBEEF);
  EXPECT_EQ(e2.rx_crc_errors, 65535);
  EXPECT_EQ(e2.rx_framing_errors, 3);
  EXPECT_EQ(e2.missed_replies, 2);
  EXPECT_EQ(e2.late_replies, 255);

  stagelink_drive d2{};
  EXPECT_EQ(frames[2].seq, 43);
  stagelink_decode_drive(frames[2].payload, &d2);
  EXPECT_EQ(d2.answered_seq, 42);
  EXPECT_EQ(d2.voltage_mv[0], INT16_MIN);
  EXPECT_EQ(d2.voltage_mv[1], INT16_MAX);
  EXPECT_EQ(d2.voltage_mv[2], -1);
  EXPECT_EQ(d2.flags, STAGELINK_DRIVE_ENABLE | STAGELINK_DRIVE_ESTOP);

  stagelink_clear_fault c2{};
  stagelink_decode_clear_fault(frames[3].payload, &c2);
  EXPECT_EQ(c2.mask, STAGELINK_ST_FAULT_MASK);
  EXPECT_EQ(frames[4].type, STAGELINK_TYPE_STOP);
  EXPECT_EQ(frames[4].length, 0);
}

TEST(StageLinkFrame, BuilderRefusesASmallBuffer) {
  uint8_t buf[STAGELINK_MAX_FRAME];
  stagelink_drive m{};
  EXPECT_EQ(stagelink_build_drive(buf, STAGELINK_HEADER_SIZE + STAGELINK_LEN_DRIVE + 1, 0, &m), 0u);
  EXPECT_EQ(stagelink_build_drive(buf, STAGELINK_HEADER_SIZE + STAGELINK_LEN_DRIVE + 2, 0, &m), 17u);
  stagelink_info i{};
  EXPECT_EQ(stagelink_build_info(buf, sizeof buf - 1, 0, &i), 0u);
}

TEST(StageLinkFrame, ParserResynchronisesOnGarbage) {
  stagelink_parser p;
  stagelink_parser_init(&p);
  const Bytes frame = drive(5, 1, 2, 3);
  // Garbage, a lone SYNC with an unknown type, then a truncated DRIVE whose body is the real frame.
  Bytes stream{0x00, 0xFF, 0x13, 0xA5, 0x77, 0x00, 0xA5, 0x02, 0x0A};
  stream.insert(stream.end(), frame.begin(), frame.end());
  stream.insert(stream.end(), {0x5A, 0xA5});  // trailing garbage and a SYNC without a frame
  stream.insert(stream.end(), frame.begin(), frame.end());
  const auto frames = parseAll(stream, p);
  ASSERT_EQ(frames.size(), 2u);
  for (const auto& f : frames) {
    stagelink_drive d{};
    stagelink_decode_drive(f.payload, &d);
    EXPECT_EQ(d.answered_seq, 5);
    EXPECT_EQ(d.voltage_mv[2], 3);
  }
  EXPECT_EQ(p.frames_ok, 2u);
  EXPECT_GE(p.framing_errors, 1u);  // the 0x77 type
  EXPECT_GE(p.crc_errors, 1u);      // the truncated DRIVE that swallowed the real frame's start
  EXPECT_GT(p.bytes_discarded, 0u);
}

TEST(StageLinkFrame, ParserDropsAndCountsBadCrcAndWrongLength) {
  stagelink_parser p;
  stagelink_parser_init(&p);
  Bytes bad = drive(1, 100, 200, 300);
  bad[8] ^= 0x10;  // one payload bit
  EXPECT_TRUE(parseAll(bad, p).empty());
  EXPECT_EQ(p.crc_errors, 1u);

  Bytes wrongLength = drive(1, 100, 200, 300);
  wrongLength[2] = 9;
  EXPECT_TRUE(parseAll(wrongLength, p).empty());
  EXPECT_EQ(p.framing_errors, 1u);

  Bytes badCrcField = drive(1, 100, 200, 300);
  badCrcField.back() ^= 0x01;
  EXPECT_TRUE(parseAll(badCrcField, p).empty());
  EXPECT_EQ(p.crc_errors, 2u);

  EXPECT_EQ(parseAll(drive(1, 100, 200, 300), p).size(), 1u);
  EXPECT_EQ(p.frames_ok, 1u);
}

TEST_F(StageLinkDevice, HandshakeReportsTheBoardAndStartsStreaming) {
  EXPECT_EQ(dev.state, STAGELINK_STATE_IDLE);
  stagelink_device_tick_hal(&dev);
  EXPECT_TRUE(board.received().empty()) << "an idle device sends no ENCODER frames";

  send(hello(STAGELINK_PROTOCOL_VERSION, 77));
  auto frames = board.received();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].type, STAGELINK_TYPE_INFO);
  EXPECT_EQ(frames[0].seq, 77);
  stagelink_info info{};
  stagelink_decode_info(frames[0].payload, &info);
  EXPECT_EQ(info.protocol_version, STAGELINK_PROTOCOL_VERSION);
  EXPECT_EQ(info.device_id, 0xC0FFEE01u);
  EXPECT_EQ(info.missed_reply_limit, STAGELINK_DEFAULT_MISSED_REPLY_LIMIT);
  EXPECT_EQ(info.counts_per_rev[2], 30000u);
  EXPECT_EQ(dev.state, STAGELINK_STATE_STREAMING);

  board.counts = {123, -456, 789};
  const stagelink_encoder e = tick();
  EXPECT_EQ(last_seq, 0);
  EXPECT_EQ(e.device_time_us, board.time_us);
  EXPECT_EQ(e.counts[0], 123);
  EXPECT_EQ(e.counts[1], -456);
  EXPECT_EQ(e.counts[2], 789);
  EXPECT_EQ(e.status & STAGELINK_ST_DRIVE_ENABLED, 0);
  tick();
  EXPECT_EQ(last_seq, 1);
}

TEST_F(StageLinkDevice, ANewHelloRestartsTheSessionButKeepsLatchedFaults) {
  handshake();
  tick();
  send(drive(last_seq, 1000, 0, 0));
  tick();
  board.inputs = STAGELINK_IN_AMP_FAULT;
  tick();
  board.inputs = 0;
  send(hello(STAGELINK_PROTOCOL_VERSION));
  ASSERT_EQ(board.received().size(), 1u);
  EXPECT_EQ(board.mv[0], 0);
  const stagelink_encoder e = tick();
  EXPECT_EQ(last_seq, 0) << "ENCODER SEQ restarts with the session";
  EXPECT_TRUE(e.status & STAGELINK_ST_FAULT_AMPLIFIER);
  EXPECT_FALSE(e.status & STAGELINK_ST_AMP_FAULT_IN);
}

TEST_F(StageLinkDevice, AnotherProtocolVersionIsRefused) {
  send(hello(STAGELINK_PROTOCOL_VERSION + 1));
  auto frames = board.received();
  ASSERT_EQ(frames.size(), 1u);
  stagelink_info info{};
  stagelink_decode_info(frames[0].payload, &info);
  EXPECT_EQ(info.protocol_version, STAGELINK_PROTOCOL_VERSION);
  EXPECT_EQ(dev.state, STAGELINK_STATE_IDLE);
  EXPECT_EQ(dev.refused_hellos, 1u);
  stagelink_device_tick_hal(&dev);
  EXPECT_TRUE(board.received().empty());
}

TEST_F(StageLinkDevice, ADriveIsOutputAtTheNextTick) {
  handshake();
  tick();
  send(drive(last_seq, 1500, -2500, 30));
  EXPECT_EQ(board.mv[0], 0) << "the drive waits for the tick";
  const stagelink_encoder e = tick();
  EXPECT_EQ(board.mv, (std::array<int16_t, 3>{1500, -2500, 30}));
  EXPECT_EQ(board.enable, 1);
  EXPECT_TRUE(e.status & STAGELINK_ST_DRIVE_ENABLED);
  EXPECT_EQ(e.applied_seq, 0);
  EXPECT_EQ(e.missed_replies, 0);

  send(drive(last_seq, 1500, -2500, 30, 0));  // enable cleared
  tick();
  EXPECT_EQ(board.mv, (std::array<int16_t, 3>{0, 0, 0}));
  EXPECT_EQ(board.enable, 0);
}

TEST_F(StageLinkDevice, VoltagesAreClampedToTheRange) {
  handshake();
  tick();
  send(drive(last_seq, 12000, -32768, 9999));
  const stagelink_encoder e = tick();
  EXPECT_EQ(board.mv, (std::array<int16_t, 3>{10000, -10000, 9999}));
  EXPECT_TRUE(e.status & STAGELINK_ST_DRIVE_LIMITED);
}

TEST_F(StageLinkDevice, WatchdogHoldsThenZeroesAfterNMissedRepliesAndLatches) {
  handshake();
  tick();
  send(drive(last_seq, 2000, 0, 0));
  tick();
  ASSERT_EQ(board.mv[0], 2000);
  // No more replies: held for N-1 periods, zeroed on the N-th.
  for (int missed = 1; missed < 3; ++missed) {
    const stagelink_encoder e = tick();
    EXPECT_EQ(board.mv[0], 2000) << "held in missed period " << missed;
    EXPECT_TRUE(e.status & STAGELINK_ST_DRIVE_HELD);
    EXPECT_EQ(e.missed_replies, missed);
  }
  stagelink_encoder e = tick();
  EXPECT_EQ(board.mv[0], 0);
  EXPECT_EQ(board.enable, 0);
  EXPECT_TRUE(e.status & STAGELINK_ST_FAULT_WATCHDOG);
  EXPECT_FALSE(e.status & STAGELINK_ST_DRIVE_HELD);
  EXPECT_EQ(dev.watchdog_trips, 1u);

  // Latched: fresh replies are not output until CLEAR_FAULT.
  for (int i = 0; i < 3; ++i) {
    send(drive(last_seq, 3000, 0, 0));
    e = tick();
    EXPECT_EQ(board.mv[0], 0);
    EXPECT_TRUE(e.status & STAGELINK_ST_FAULT_WATCHDOG);
  }
  send(clearFault(STAGELINK_ST_FAULT_WATCHDOG));
  send(drive(last_seq, 3000, 0, 0));
  e = tick();
  EXPECT_FALSE(e.status & STAGELINK_ST_FAULT_WATCHDOG);
  EXPECT_EQ(board.mv[0], 3000);
  EXPECT_EQ(dev.watchdog_trips, 1u);
}

TEST_F(StageLinkDevice, MissedReplyLimitComesFromTheBoard) {
  stagelink_info info = boardInfo();
  info.missed_reply_limit = 1;
  stagelink_device_init(&dev, &board.hal, &info);
  handshake();
  tick();
  send(drive(last_seq, 2000, 0, 0));
  tick();
  ASSERT_EQ(board.mv[0], 2000);
  const stagelink_encoder e = tick();
  EXPECT_EQ(board.mv[0], 0);
  EXPECT_TRUE(e.status & STAGELINK_ST_FAULT_WATCHDOG);
}

TEST_F(StageLinkDevice, LateRepliesCountAndTooOldOnesAreRejected) {
  handshake();
  tick();                     // seq 0
  tick();                     // seq 1
  send(drive(0, 100, 0, 0));  // answers the previous ENCODER: late but fresh enough
  tick();
  EXPECT_EQ(board.mv[0], 100);
  EXPECT_EQ(dev.late_replies, 1u);
  send(drive(0, 200, 0, 0));  // the same ENCODER again: superseded
  tick();
  EXPECT_EQ(board.mv[0], 100);
  EXPECT_EQ(dev.stale_replies, 1u);
  send(drive(static_cast<uint16_t>(last_seq - 3), 300, 0, 0));  // older than N periods
  send(drive(static_cast<uint16_t>(last_seq + 1), 400, 0, 0));  // answers an ENCODER not yet sent
  EXPECT_EQ(dev.stale_replies, 3u);
}

TEST_F(StageLinkDevice, EstopFlagZeroesAtOnceAndLatches) {
  handshake();
  tick();
  send(drive(last_seq, -4000, 4000, 100));
  tick();
  ASSERT_EQ(board.mv[1], 4000);
  const int writesBefore = board.writes;
  EXPECT_EQ(dev.estops, 0u);
  board.time_us += 370;  // inside the period: the record has the receipt's time, not the tick's
  send(drive(last_seq, -4000, 4000, 100, STAGELINK_DRIVE_ENABLE | STAGELINK_DRIVE_ESTOP));
  EXPECT_GT(board.writes, writesBefore) << "zeroed on receipt, not at the next tick";
  EXPECT_EQ(board.mv, (std::array<int16_t, 3>{0, 0, 0}));
  EXPECT_EQ(board.enable, 0);
  EXPECT_EQ(dev.estops, 1u);
  EXPECT_EQ(dev.estop_time_us, board.time_us);
  EXPECT_EQ(dev.estop_period_seq, last_seq);
  const uint32_t zeroedUs = board.time_us;
  board.time_us += 200;  // a second ESTOP while latched: counted, the record keeps the zeroing
  send(drive(last_seq, 0, 0, 0, STAGELINK_DRIVE_ESTOP));
  EXPECT_EQ(dev.estops, 2u);
  EXPECT_EQ(dev.estop_time_us, zeroedUs);
  send(drive(last_seq, -4000, 4000, 100));
  stagelink_encoder e = tick();
  EXPECT_TRUE(e.status & STAGELINK_ST_FAULT_ESTOP);
  EXPECT_EQ(board.mv[1], 0);
  send(clearFault(STAGELINK_ST_FAULT_ESTOP));
  send(drive(last_seq, -4000, 4000, 100));
  e = tick();
  EXPECT_FALSE(e.status & STAGELINK_ST_FAULT_MASK);
  EXPECT_EQ(board.mv[1], 4000);
}

TEST_F(StageLinkDevice, EstopInputLatchesUntilReleasedAndCleared) {
  handshake();
  tick();
  send(drive(last_seq, 1000, 0, 0));
  tick();
  board.inputs = STAGELINK_IN_ESTOP;
  send(drive(last_seq, 1000, 0, 0));
  stagelink_encoder e = tick();
  EXPECT_EQ(board.mv[0], 0);
  EXPECT_TRUE(e.status & STAGELINK_ST_ESTOP_IN);
  EXPECT_TRUE(e.status & STAGELINK_ST_FAULT_ESTOP);
  send(clearFault(STAGELINK_ST_FAULT_ESTOP));  // refused: the input is still active
  send(drive(last_seq, 1000, 0, 0));
  e = tick();
  EXPECT_TRUE(e.status & STAGELINK_ST_FAULT_ESTOP);
  board.inputs = 0;
  send(drive(last_seq, 1000, 0, 0));
  e = tick();
  EXPECT_TRUE(e.status & STAGELINK_ST_FAULT_ESTOP) << "released but not cleared";
  EXPECT_EQ(board.mv[0], 0);
  send(clearFault(STAGELINK_ST_FAULT_ESTOP));
  send(drive(last_seq, 1000, 0, 0));
  e = tick();
  EXPECT_FALSE(e.status & STAGELINK_ST_FAULT_ESTOP);
  EXPECT_EQ(board.mv[0], 1000);
}

TEST_F(StageLinkDevice, AmplifierFaultLatches) {
  handshake();
  tick();
  board.inputs = STAGELINK_IN_AMP_FAULT;
  send(drive(last_seq, 1000, 0, 0));
  stagelink_encoder e = tick();
  EXPECT_TRUE(e.status & STAGELINK_ST_AMP_FAULT_IN);
  EXPECT_TRUE(e.status & STAGELINK_ST_FAULT_AMPLIFIER);
  EXPECT_EQ(board.enable, 0);
}

TEST_F(StageLinkDevice, LimitSwitchesAreReportedAndBlockMotionIntoThem) {
  handshake();
  tick();
  board.inputs = STAGELINK_IN_LIMIT_X_POS | STAGELINK_IN_LIMIT_Y_NEG | STAGELINK_IN_LIMIT_T_NEG;
  send(drive(last_seq, 500, -500, 500));  // X and Y into their switches, theta away from its switch
  stagelink_encoder e = tick();
  EXPECT_EQ(e.status & STAGELINK_ST_INPUT_MASK,
            STAGELINK_ST_LIMIT_X_POS | STAGELINK_ST_LIMIT_Y_NEG | STAGELINK_ST_LIMIT_T_NEG);
  EXPECT_EQ(board.mv, (std::array<int16_t, 3>{0, 0, 500}));
  EXPECT_TRUE(e.status & STAGELINK_ST_DRIVE_LIMITED);
  EXPECT_FALSE(e.status & STAGELINK_ST_FAULT_MASK) << "a limit switch is not a latched fault";
  send(drive(last_seq, -500, 500, 500));  // away from the switches
  e = tick();
  EXPECT_EQ(board.mv, (std::array<int16_t, 3>{-500, 500, 500}));
  EXPECT_FALSE(e.status & STAGELINK_ST_DRIVE_LIMITED);
}

TEST_F(StageLinkDevice, CorruptFramesAreDroppedAndReported) {
  handshake();
  tick();
  Bytes bad = drive(last_seq, 1000, 0, 0);
  bad[6] ^= 0x80;
  send(bad);
  stagelink_encoder e = tick();
  EXPECT_EQ(board.mv[0], 0);
  EXPECT_EQ(e.rx_crc_errors, 1);
  EXPECT_EQ(e.missed_replies, 1);
}

TEST_F(StageLinkDevice, StopReturnsToIdleWithTheDriveZeroed) {
  handshake();
  tick();
  send(drive(last_seq, 1000, 0, 0));
  tick();
  Bytes stop(STAGELINK_MAX_FRAME);
  stop.resize(stagelink_build_stop(stop.data(), stop.size(), 0));
  send(stop);
  EXPECT_EQ(board.mv[0], 0);
  EXPECT_EQ(dev.state, STAGELINK_STATE_IDLE);
  stagelink_device_tick_hal(&dev);
  EXPECT_TRUE(board.received().empty());
}

// Random bytes, random frames and bit flips, interleaved with ticks (fixed seed): the device never
// crashes, never outputs outside the range or while a fault is latched, and the parser keeps up.
TEST_F(StageLinkDevice, RandomByteStreamsAreSafe) {
  std::mt19937 rng(20261222u);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> choice(0, 9);
  std::uniform_int_distribution<int> mv(-32768, 32767);
  size_t encoders = 0;
  for (int period = 0; period < 20000; ++period) {
    Bytes chunk;
    switch (choice(rng)) {
      case 0:
        chunk = hello(static_cast<uint16_t>(choice(rng) < 8 ? 1 : byte(rng)));
        break;
      case 1:
        chunk = clearFault(static_cast<uint16_t>(byte(rng) << 8 | byte(rng)));
        break;
      case 2:
      case 3:
        for (int i = 0, n = byte(rng) % 40; i < n; ++i) chunk.push_back(static_cast<uint8_t>(byte(rng)));
        break;
      default:
        chunk = drive(static_cast<uint16_t>(last_seq - static_cast<uint16_t>(choice(rng) % 3)),
                      static_cast<int16_t>(mv(rng)), static_cast<int16_t>(mv(rng)), static_cast<int16_t>(mv(rng)),
                      static_cast<uint8_t>(choice(rng) == 0 ? byte(rng) : STAGELINK_DRIVE_ENABLE));
        break;
    }
    if (!chunk.empty() && choice(rng) == 0) chunk[static_cast<size_t>(byte(rng)) % chunk.size()] ^= 0x04;
    send(chunk);
    board.inputs = choice(rng) == 0 ? static_cast<uint8_t>(byte(rng)) : 0;
    board.counts[0] += 1;
    board.time_us += 1000;
    stagelink_device_tick_hal(&dev);
    for (const auto& f : board.received()) {
      ASSERT_TRUE(f.type == STAGELINK_TYPE_ENCODER || f.type == STAGELINK_TYPE_INFO);
      if (f.type == STAGELINK_TYPE_ENCODER) {
        last_seq = f.seq;
        ++encoders;
      }
    }
    ASSERT_LE(dev.parser.fill, sizeof dev.parser.buf);
    for (int a = 0; a < 3; ++a) {
      ASSERT_GE(board.mv[a], -10000);
      ASSERT_LE(board.mv[a], 10000);
    }
    if (dev.faults != 0 || board.enable == 0) {
      ASSERT_EQ(board.mv, (std::array<int16_t, 3>{0, 0, 0}));
    }
  }
  EXPECT_GT(encoders, 10000u);
  EXPECT_GT(dev.parser.frames_ok, 10000u);
  EXPECT_GT(dev.parser.crc_errors, 0u);
  EXPECT_EQ(board.host_parser.crc_errors + board.host_parser.framing_errors, 0u);
}

// Pure noise never yields a frame that breaks the length contract.
TEST(StageLinkFrame, RandomNoiseNeverYieldsAMalformedFrame) {
  std::mt19937 rng(17u);
  std::uniform_int_distribution<int> byte(0, 255);
  stagelink_parser p;
  stagelink_parser_init(&p);
  stagelink_frame f;
  for (int i = 0; i < 200000; ++i) {
    // Bias towards SYNC and known types so candidates reach the CRC check.
    const int r = byte(rng);
    const uint8_t b = r < 20 ? STAGELINK_SYNC : (r < 40 ? STAGELINK_TYPE_DRIVE : static_cast<uint8_t>(byte(rng)));
    if (stagelink_parser_push(&p, b, &f)) {
      ASSERT_EQ(static_cast<int>(f.length), stagelink_payload_length(f.type));
    }
    ASSERT_LE(p.fill, sizeof p.buf);
  }
  EXPECT_GT(p.crc_errors + p.framing_errors, 0u);
}

}  // namespace
