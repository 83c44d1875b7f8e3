/* StageLink device side: see stagelink_device.h and docs/stagelink.md. */
#include "stagelink_device.h"

#include <string.h>

static const uint8_t kLimitNeg[STAGELINK_AXES] = {STAGELINK_IN_LIMIT_X_NEG, STAGELINK_IN_LIMIT_Y_NEG,
                                                  STAGELINK_IN_LIMIT_T_NEG};
static const uint8_t kLimitPos[STAGELINK_AXES] = {STAGELINK_IN_LIMIT_X_POS, STAGELINK_IN_LIMIT_Y_POS,
                                                  STAGELINK_IN_LIMIT_T_POS};

static void write_output(stagelink_device* dev, const int16_t mv[STAGELINK_AXES], int enable) {
  memcpy(dev->output_mv, mv, sizeof dev->output_mv);
  dev->output_enabled = enable;
  if (dev->hal && dev->hal->write_drive) dev->hal->write_drive(dev->hal->ctx, mv, enable);
}

static void zero_output(stagelink_device* dev) {
  static const int16_t zero[STAGELINK_AXES] = {0, 0, 0};
  write_output(dev, zero, 0);
}

static void transmit(stagelink_device* dev, const uint8_t* bytes, size_t n) {
  if (n > 0 && dev->hal && dev->hal->transmit) dev->hal->transmit(dev->hal->ctx, bytes, n);
}

/* A fault latches, drops the accepted command (a cleared fault needs a fresh DRIVE) and zeroes the
 * output at once. */
static void latch_fault(stagelink_device* dev, uint16_t fault) {
  dev->faults = (uint16_t)(dev->faults | fault);
  dev->have_drive = 0;
  if (dev->output_enabled || dev->output_mv[0] || dev->output_mv[1] || dev->output_mv[2]) zero_output(dev);
}

void stagelink_device_init(stagelink_device* dev, const stagelink_hal* hal, const stagelink_info* info) {
  memset(dev, 0, sizeof *dev);
  dev->hal = hal;
  dev->info = *info;
  dev->info.protocol_version = STAGELINK_PROTOCOL_VERSION;
  if (dev->info.missed_reply_limit == 0) dev->info.missed_reply_limit = STAGELINK_DEFAULT_MISSED_REPLY_LIMIT;
  if (dev->info.axes == 0 || dev->info.axes > STAGELINK_AXES) dev->info.axes = STAGELINK_AXES;
  stagelink_parser_init(&dev->parser);
  dev->state = STAGELINK_STATE_IDLE;
  zero_output(dev);
}

static int16_t clamp_mv(int16_t v, int16_t lo, int16_t hi) { return v < lo ? lo : (v > hi ? hi : v); }

void stagelink_device_tick(stagelink_device* dev, const stagelink_sample* s) {
  int16_t mv[STAGELINK_AXES] = {0, 0, 0};
  int enable = 0;
  int held = 0;
  int limited = 0;
  unsigned a;

  dev->inputs = s->inputs;
  if (s->inputs & STAGELINK_IN_AMP_FAULT) latch_fault(dev, STAGELINK_ST_FAULT_AMPLIFIER);
  if (s->inputs & STAGELINK_IN_ESTOP) latch_fault(dev, STAGELINK_ST_FAULT_ESTOP);

  /* Watchdog: a period without a newly accepted DRIVE is missed; the N-th consecutive one trips. */
  if (dev->state == STAGELINK_STATE_STREAMING && dev->sent_any) {
    if (dev->new_reply) {
      dev->missed_replies = 0;
    } else {
      if (dev->missed_replies < 255u) ++dev->missed_replies;
      held = dev->have_drive;
      if (dev->missed_replies >= dev->info.missed_reply_limit && !(dev->faults & STAGELINK_ST_FAULT_WATCHDOG)) {
        ++dev->watchdog_trips;
        latch_fault(dev, STAGELINK_ST_FAULT_WATCHDOG);
        held = 0;
      }
    }
  }
  dev->new_reply = 0;

  if (dev->state == STAGELINK_STATE_STREAMING && dev->faults == 0 && dev->have_drive &&
      (dev->drive.flags & STAGELINK_DRIVE_ENABLE)) {
    enable = 1;
    for (a = 0; a < dev->info.axes; ++a) {
      int16_t v = clamp_mv(dev->drive.voltage_mv[a], dev->info.voltage_min_mv, dev->info.voltage_max_mv);
      /* A limit switch blocks motion further into it; motion away from it stays possible. */
      if ((v > 0 && (s->inputs & kLimitPos[a])) || (v < 0 && (s->inputs & kLimitNeg[a]))) {
        v = 0;
        limited = 1;
      }
      if (v != dev->drive.voltage_mv[a]) limited = 1;
      mv[a] = v;
    }
  }
  write_output(dev, mv, enable);

  dev->status =
      (uint16_t)((s->inputs & STAGELINK_ST_INPUT_MASK) | dev->faults | (enable ? STAGELINK_ST_DRIVE_ENABLED : 0u) |
                 (held && enable ? STAGELINK_ST_DRIVE_HELD : 0u) | (limited ? STAGELINK_ST_DRIVE_LIMITED : 0u));

  if (dev->state == STAGELINK_STATE_STREAMING) {
    stagelink_encoder e;
    uint8_t frame[STAGELINK_MAX_FRAME];
    size_t n;
    e.device_time_us = s->time_us;
    for (a = 0; a < STAGELINK_AXES; ++a) e.counts[a] = a < dev->info.axes ? s->counts[a] : 0;
    e.status = dev->status;
    e.applied_seq = dev->have_drive ? dev->drive.answered_seq : 0u;
    e.rx_crc_errors = (uint16_t)dev->parser.crc_errors;
    e.rx_framing_errors = (uint16_t)dev->parser.framing_errors;
    e.missed_replies = dev->missed_replies;
    e.late_replies = (uint8_t)dev->late_replies;
    n = stagelink_build_encoder(frame, sizeof frame, dev->next_seq, &e);
    dev->last_sent_seq = dev->next_seq;
    dev->next_seq = (uint16_t)(dev->next_seq + 1u);
    dev->sent_any = 1;
    transmit(dev, frame, n);
  }
}

void stagelink_device_tick_hal(stagelink_device* dev) {
  stagelink_sample s;
  const stagelink_hal* h = dev->hal;
  memset(&s, 0, sizeof s);
  if (h) {
    if (h->time_us) s.time_us = h->time_us(h->ctx);
    if (h->read_encoders) h->read_encoders(h->ctx, s.counts);
    if (h->read_inputs) s.inputs = h->read_inputs(h->ctx);
  }
  stagelink_device_tick(dev, &s);
}

static void handle_hello(stagelink_device* dev, const stagelink_frame* f) {
  stagelink_hello hello;
  uint8_t frame[STAGELINK_MAX_FRAME];
  stagelink_decode_hello(f->payload, &hello);
  /* A new session starts from a zero drive; latched faults survive it (the host must clear them). */
  dev->have_drive = 0;
  dev->new_reply = 0;
  dev->missed_replies = 0;
  dev->sent_any = 0;
  dev->next_seq = 0;
  zero_output(dev);
  if (hello.protocol_version == STAGELINK_PROTOCOL_VERSION) {
    dev->state = STAGELINK_STATE_STREAMING;
  } else {
    ++dev->refused_hellos;
    dev->state = STAGELINK_STATE_IDLE;
  }
  /* INFO echoes the HELLO's SEQ and always carries the device's version, so a host with another
   * version can name both in its refusal. */
  transmit(dev, frame, stagelink_build_info(frame, sizeof frame, f->seq, &dev->info));
}

static void handle_drive(stagelink_device* dev, const stagelink_frame* f) {
  stagelink_drive d;
  uint16_t age;
  stagelink_decode_drive(f->payload, &d);
  /* E-stop is honoured in any state and whatever the sequence. */
  if (d.flags & STAGELINK_DRIVE_ESTOP) {
    const int latched = (dev->faults & STAGELINK_ST_FAULT_ESTOP) != 0;
    latch_fault(dev, STAGELINK_ST_FAULT_ESTOP);
    ++dev->estops;
    if (!latched) { /* this frame zeroed the output: record when */
      dev->estop_time_us = (dev->hal && dev->hal->time_us) ? dev->hal->time_us(dev->hal->ctx) : 0u;
      dev->estop_period_seq = dev->last_sent_seq;
    }
    return;
  }
  if (dev->state != STAGELINK_STATE_STREAMING || !dev->sent_any) {
    ++dev->unexpected_frames;
    return;
  }
  age = (uint16_t)(dev->last_sent_seq - d.answered_seq);
  if (age >= dev->info.missed_reply_limit ||
      (dev->have_drive && (int16_t)(uint16_t)(d.answered_seq - dev->drive.answered_seq) <= 0)) {
    ++dev->stale_replies;
    return;
  }
  if (age > 0) ++dev->late_replies;
  dev->drive = d;
  dev->have_drive = 1;
  dev->new_reply = 1;
}

static void handle_clear_fault(stagelink_device* dev, const stagelink_frame* f) {
  stagelink_clear_fault c;
  uint16_t clear;
  stagelink_decode_clear_fault(f->payload, &c);
  /* A fault whose cause is still present (e-stop input, amplifier fault input) latches again at the
   * next tick, before any output. */
  clear = (uint16_t)(c.mask & STAGELINK_ST_FAULT_MASK);
  if (clear & STAGELINK_ST_FAULT_WATCHDOG) dev->missed_replies = 0;
  /* The output resumes only with a DRIVE accepted after the clear. */
  if (clear & dev->faults) dev->have_drive = 0;
  dev->faults = (uint16_t)(dev->faults & ~clear);
}

uint8_t stagelink_device_rx_byte(stagelink_device* dev, uint8_t byte) {
  stagelink_frame f;
  if (!stagelink_parser_push(&dev->parser, byte, &f)) return 0;
  switch (f.type) {
    case STAGELINK_TYPE_HELLO:
      handle_hello(dev, &f);
      break;
    case STAGELINK_TYPE_DRIVE:
      handle_drive(dev, &f);
      break;
    case STAGELINK_TYPE_CLEAR_FAULT:
      handle_clear_fault(dev, &f);
      break;
    case STAGELINK_TYPE_STOP:
      dev->state = STAGELINK_STATE_IDLE;
      dev->have_drive = 0;
      dev->new_reply = 0;
      zero_output(dev);
      break;
    default: /* INFO, ENCODER: device-to-host frames */
      ++dev->unexpected_frames;
      break;
  }
  return f.type;
}
