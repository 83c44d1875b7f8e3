/* StageLink frames: see stagelink_frame.h and docs/stagelink.md. */
#include "stagelink_frame.h"

#include <string.h>

uint16_t stagelink_crc16(uint16_t crc, const uint8_t* data, size_t len) {
  size_t i;
  int bit;
  for (i = 0; i < len; ++i) {
    crc = (uint16_t)(crc ^ (uint16_t)((uint16_t)data[i] << 8));
    for (bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000u) ? (uint16_t)((uint16_t)(crc << 1) ^ 0x1021u) : (uint16_t)(crc << 1);
    }
  }
  return crc;
}

int stagelink_payload_length(uint8_t type) {
  switch (type) {
    case STAGELINK_TYPE_HELLO:
      return (int)STAGELINK_LEN_HELLO;
    case STAGELINK_TYPE_DRIVE:
      return (int)STAGELINK_LEN_DRIVE;
    case STAGELINK_TYPE_CLEAR_FAULT:
      return (int)STAGELINK_LEN_CLEAR_FAULT;
    case STAGELINK_TYPE_STOP:
      return (int)STAGELINK_LEN_STOP;
    case STAGELINK_TYPE_INFO:
      return (int)STAGELINK_LEN_INFO;
    case STAGELINK_TYPE_ENCODER:
      return (int)STAGELINK_LEN_ENCODER;
    default:
      return -1;
  }
}

/* Little-endian field access. */
static void put_u16(uint8_t* p, uint16_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)(v >> 8);
}
static void put_u32(uint8_t* p, uint32_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)((v >> 8) & 0xFFu);
  p[2] = (uint8_t)((v >> 16) & 0xFFu);
  p[3] = (uint8_t)(v >> 24);
}
static uint16_t get_u16(const uint8_t* p) { return (uint16_t)((uint16_t)p[0] | (uint16_t)((uint16_t)p[1] << 8)); }
static uint32_t get_u32(const uint8_t* p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
/* Two's complement conversions without implementation-defined casts of out-of-range values. */
static uint16_t from_i16(int16_t v) { return v < 0 ? (uint16_t)(0xFFFFu - (uint16_t)(-(v + 1))) : (uint16_t)v; }
static uint32_t from_i32(int32_t v) { return v < 0 ? (uint32_t)(0xFFFFFFFFu - (uint32_t)(-(v + 1))) : (uint32_t)v; }
static int16_t to_i16(uint16_t u) { return u >= 0x8000u ? (int16_t)(-(int16_t)(0xFFFFu - u) - 1) : (int16_t)u; }
static int32_t to_i32(uint32_t u) { return u >= 0x80000000u ? (int32_t)(-(int32_t)(0xFFFFFFFFu - u) - 1) : (int32_t)u; }

/* Writes header and CRC around a payload already placed at out + STAGELINK_HEADER_SIZE. */
static size_t finish_frame(uint8_t* out, size_t out_size, uint8_t type, uint16_t seq, size_t len) {
  size_t total = STAGELINK_HEADER_SIZE + len + STAGELINK_CRC_SIZE;
  uint16_t crc;
  if (out_size < total) return 0;
  out[0] = (uint8_t)STAGELINK_SYNC;
  out[1] = type;
  out[2] = (uint8_t)len;
  put_u16(out + 3, seq);
  crc = stagelink_crc16(STAGELINK_CRC_INIT, out + 1, STAGELINK_HEADER_SIZE - 1u + len);
  put_u16(out + STAGELINK_HEADER_SIZE + len, crc);
  return total;
}

#define FITS(out_size, len) ((out_size) >= STAGELINK_HEADER_SIZE + (len) + STAGELINK_CRC_SIZE)

size_t stagelink_build_hello(uint8_t* out, size_t out_size, uint16_t seq, const stagelink_hello* m) {
  if (!FITS(out_size, STAGELINK_LEN_HELLO)) return 0;
  put_u16(out + STAGELINK_HEADER_SIZE, m->protocol_version);
  return finish_frame(out, out_size, STAGELINK_TYPE_HELLO, seq, STAGELINK_LEN_HELLO);
}

size_t stagelink_build_info(uint8_t* out, size_t out_size, uint16_t seq, const stagelink_info* m) {
  uint8_t* p = out + STAGELINK_HEADER_SIZE;
  unsigned a;
  if (!FITS(out_size, STAGELINK_LEN_INFO)) return 0;
  put_u16(p + 0, m->protocol_version);
  put_u32(p + 2, m->device_id);
  p[6] = m->axes;
  p[7] = m->missed_reply_limit;
  put_u32(p + 8, m->control_period_us);
  for (a = 0; a < STAGELINK_AXES; ++a) {
    put_u32(p + 12 + 4 * a, m->counts_per_rev[a]);
    put_u32(p + 24 + 4 * a, from_i32(m->travel_min_counts[a]));
    put_u32(p + 36 + 4 * a, from_i32(m->travel_max_counts[a]));
  }
  put_u16(p + 48, from_i16(m->voltage_min_mv));
  put_u16(p + 50, from_i16(m->voltage_max_mv));
  return finish_frame(out, out_size, STAGELINK_TYPE_INFO, seq, STAGELINK_LEN_INFO);
}

size_t stagelink_build_encoder(uint8_t* out, size_t out_size, uint16_t seq, const stagelink_encoder* m) {
  uint8_t* p = out + STAGELINK_HEADER_SIZE;
  unsigned a;
  if (!FITS(out_size, STAGELINK_LEN_ENCODER)) return 0;
  put_u32(p + 0, m->device_time_us);
  for (a = 0; a < STAGELINK_AXES; ++a) put_u32(p + 4 + 4 * a, from_i32(m->counts[a]));
  put_u16(p + 16, m->status);
  put_u16(p + 18, m->applied_seq);
  put_u16(p + 20, m->rx_crc_errors);
  put_u16(p + 22, m->rx_framing_errors);
  p[24] = m->missed_replies;
  p[25] = m->late_replies;
  return finish_frame(out, out_size, STAGELINK_TYPE_ENCODER, seq, STAGELINK_LEN_ENCODER);
}

size_t stagelink_build_drive(uint8_t* out, size_t out_size, uint16_t seq, const stagelink_drive* m) {
  uint8_t* p = out + STAGELINK_HEADER_SIZE;
  unsigned a;
  if (!FITS(out_size, STAGELINK_LEN_DRIVE)) return 0;
  put_u16(p + 0, m->answered_seq);
  for (a = 0; a < STAGELINK_AXES; ++a) put_u16(p + 2 + 2 * a, from_i16(m->voltage_mv[a]));
  p[8] = m->flags;
  p[9] = 0;
  return finish_frame(out, out_size, STAGELINK_TYPE_DRIVE, seq, STAGELINK_LEN_DRIVE);
}

size_t stagelink_build_clear_fault(uint8_t* out, size_t out_size, uint16_t seq, const stagelink_clear_fault* m) {
  if (!FITS(out_size, STAGELINK_LEN_CLEAR_FAULT)) return 0;
  put_u16(out + STAGELINK_HEADER_SIZE, m->mask);
  return finish_frame(out, out_size, STAGELINK_TYPE_CLEAR_FAULT, seq, STAGELINK_LEN_CLEAR_FAULT);
}

size_t stagelink_build_stop(uint8_t* out, size_t out_size, uint16_t seq) {
  return finish_frame(out, out_size, STAGELINK_TYPE_STOP, seq, STAGELINK_LEN_STOP);
}

void stagelink_decode_hello(const uint8_t* p, stagelink_hello* m) { m->protocol_version = get_u16(p); }

void stagelink_decode_info(const uint8_t* p, stagelink_info* m) {
  unsigned a;
  m->protocol_version = get_u16(p + 0);
  m->device_id = get_u32(p + 2);
  m->axes = p[6];
  m->missed_reply_limit = p[7];
  m->control_period_us = get_u32(p + 8);
  for (a = 0; a < STAGELINK_AXES; ++a) {
    m->counts_per_rev[a] = get_u32(p + 12 + 4 * a);
    m->travel_min_counts[a] = to_i32(get_u32(p + 24 + 4 * a));
    m->travel_max_counts[a] = to_i32(get_u32(p + 36 + 4 * a));
  }
  m->voltage_min_mv = to_i16(get_u16(p + 48));
  m->voltage_max_mv = to_i16(get_u16(p + 50));
}

void stagelink_decode_encoder(const uint8_t* p, stagelink_encoder* m) {
  unsigned a;
  m->device_time_us = get_u32(p + 0);
  for (a = 0; a < STAGELINK_AXES; ++a) m->counts[a] = to_i32(get_u32(p + 4 + 4 * a));
  m->status = get_u16(p + 16);
  m->applied_seq = get_u16(p + 18);
  m->rx_crc_errors = get_u16(p + 20);
  m->rx_framing_errors = get_u16(p + 22);
  m->missed_replies = p[24];
  m->late_replies = p[25];
}

void stagelink_decode_drive(const uint8_t* p, stagelink_drive* m) {
  unsigned a;
  m->answered_seq = get_u16(p + 0);
  for (a = 0; a < STAGELINK_AXES; ++a) m->voltage_mv[a] = to_i16(get_u16(p + 2 + 2 * a));
  m->flags = p[8];
}

void stagelink_decode_clear_fault(const uint8_t* p, stagelink_clear_fault* m) { m->mask = get_u16(p); }

void stagelink_parser_init(stagelink_parser* p) { memset(p, 0, sizeof *p); }

/* Drops the head byte (the SYNC of a rejected candidate, or garbage) and everything up to the next
 * SYNC in the buffer. */
static void drop_head(stagelink_parser* p) {
  size_t next = 1;
  while (next < p->fill && p->buf[next] != STAGELINK_SYNC) ++next;
  p->bytes_discarded += (uint32_t)next;
  p->fill -= next;
  memmove(p->buf, p->buf + next, p->fill);
}

int stagelink_parser_push(stagelink_parser* p, uint8_t byte, stagelink_frame* out) {
  if (p->fill >= sizeof p->buf) drop_head(p); /* cannot happen with a consistent state; defensive */
  p->buf[p->fill++] = byte;
  while (p->fill > 0) {
    int len;
    size_t total;
    uint16_t crc;
    if (p->buf[0] != STAGELINK_SYNC) {
      drop_head(p);
      continue;
    }
    if (p->fill < 3) return 0;
    len = stagelink_payload_length(p->buf[1]);
    if (len < 0 || p->buf[2] != (uint8_t)len) {
      ++p->framing_errors;
      drop_head(p);
      continue;
    }
    total = STAGELINK_HEADER_SIZE + (size_t)len + STAGELINK_CRC_SIZE;
    if (p->fill < total) return 0;
    crc = stagelink_crc16(STAGELINK_CRC_INIT, p->buf + 1, STAGELINK_HEADER_SIZE - 1u + (size_t)len);
    if (crc != get_u16(p->buf + STAGELINK_HEADER_SIZE + (size_t)len)) {
      ++p->crc_errors;
      drop_head(p);
      continue;
    }
    out->type = p->buf[1];
    out->length = (uint8_t)len;
    out->seq = get_u16(p->buf + 3);
    memcpy(out->payload, p->buf + STAGELINK_HEADER_SIZE, (size_t)len);
    ++p->frames_ok;
    p->fill -= total;
    memmove(p->buf, p->buf + total, p->fill);
    return 1;
  }
  return 0;
}
