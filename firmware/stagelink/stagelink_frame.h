/* StageLink frames: CRC, builders and a byte-at-a-time parser (docs/stagelink.md).
 *
 * Portable C99, no heap, no OS; only <stdint.h>, <stddef.h> and <string.h>. Shared by the device
 * (firmware, emulator) and the host driver, so both sides speak through one codec.
 *
 * Wire format (all multi-byte fields little-endian):
 *   offset 0  SYNC  0xA5
 *          1  TYPE  u8   (STAGELINK_TYPE_*)
 *          2  LEN   u8   payload length; must equal the fixed length of TYPE
 *          3  SEQ   u16  sender's frame sequence (ENCODER: the period number)
 *          5  PAYLOAD[LEN]
 *     5 + LEN CRC   u16  CRC-16/CCITT-FALSE over TYPE..end of PAYLOAD (SYNC excluded)
 */
#ifndef STAGELINK_FRAME_H
#define STAGELINK_FRAME_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define STAGELINK_PROTOCOL_VERSION 1u
#define STAGELINK_SYNC 0xA5u
#define STAGELINK_HEADER_SIZE 5u
#define STAGELINK_CRC_SIZE 2u
#define STAGELINK_AXES 3u

/* Frame types: host -> device below 0x80, device -> host from 0x80. */
#define STAGELINK_TYPE_HELLO 0x01u
#define STAGELINK_TYPE_DRIVE 0x02u
#define STAGELINK_TYPE_CLEAR_FAULT 0x03u
#define STAGELINK_TYPE_STOP 0x04u
#define STAGELINK_TYPE_INFO 0x81u
#define STAGELINK_TYPE_ENCODER 0x82u

/* Fixed payload lengths (bytes). */
#define STAGELINK_LEN_HELLO 2u
#define STAGELINK_LEN_DRIVE 10u
#define STAGELINK_LEN_CLEAR_FAULT 2u
#define STAGELINK_LEN_STOP 0u
#define STAGELINK_LEN_INFO 52u
#define STAGELINK_LEN_ENCODER 26u
#define STAGELINK_MAX_PAYLOAD STAGELINK_LEN_INFO
#define STAGELINK_MAX_FRAME (STAGELINK_HEADER_SIZE + STAGELINK_MAX_PAYLOAD + STAGELINK_CRC_SIZE)

/* ENCODER status bits. Bits 0-7 mirror the board inputs of the same period; bits 8-10 are latched
 * faults (cleared only by CLEAR_FAULT once their cause is gone); bits 11-13 describe the output. */
#define STAGELINK_ST_LIMIT_X_NEG 0x0001u
#define STAGELINK_ST_LIMIT_X_POS 0x0002u
#define STAGELINK_ST_LIMIT_Y_NEG 0x0004u
#define STAGELINK_ST_LIMIT_Y_POS 0x0008u
#define STAGELINK_ST_LIMIT_T_NEG 0x0010u
#define STAGELINK_ST_LIMIT_T_POS 0x0020u
#define STAGELINK_ST_AMP_FAULT_IN 0x0040u
#define STAGELINK_ST_ESTOP_IN 0x0080u
#define STAGELINK_ST_FAULT_WATCHDOG 0x0100u
#define STAGELINK_ST_FAULT_ESTOP 0x0200u
#define STAGELINK_ST_FAULT_AMPLIFIER 0x0400u
#define STAGELINK_ST_DRIVE_ENABLED 0x0800u
#define STAGELINK_ST_DRIVE_HELD 0x1000u
#define STAGELINK_ST_DRIVE_LIMITED 0x2000u
#define STAGELINK_ST_INPUT_MASK 0x00FFu
#define STAGELINK_ST_FAULT_MASK 0x0700u

/* DRIVE flags. */
#define STAGELINK_DRIVE_ENABLE 0x01u
#define STAGELINK_DRIVE_ESTOP 0x02u

/* CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor.
 * "123456789" -> 0x29B1. Pass STAGELINK_CRC_INIT as crc to start, the previous result to continue. */
#define STAGELINK_CRC_INIT 0xFFFFu
uint16_t stagelink_crc16(uint16_t crc, const uint8_t* data, size_t len);

/* Fixed payload length of a known type, or -1 for an unknown type. */
int stagelink_payload_length(uint8_t type);

typedef struct stagelink_hello {
  uint16_t protocol_version;
} stagelink_hello;

typedef struct stagelink_info {
  uint16_t protocol_version;
  uint32_t device_id;
  uint8_t axes;               /* 1..3; axis order X, Y, theta */
  uint8_t missed_reply_limit; /* N: the drive is zeroed on the N-th consecutive missed period */
  uint32_t control_period_us;
  uint32_t counts_per_rev[STAGELINK_AXES];
  int32_t travel_min_counts[STAGELINK_AXES];
  int32_t travel_max_counts[STAGELINK_AXES];
  int16_t voltage_min_mv; /* output range of every axis, e.g. -10000..10000 */
  int16_t voltage_max_mv;
} stagelink_info;

typedef struct stagelink_encoder {
  uint32_t device_time_us; /* free-running, wraps at 2^32 */
  int32_t counts[STAGELINK_AXES];
  uint16_t status;            /* STAGELINK_ST_* */
  uint16_t applied_seq;       /* ENCODER seq answered by the DRIVE applied this period */
  uint16_t rx_crc_errors;     /* device's counters, wrap at 2^16 */
  uint16_t rx_framing_errors; /* unknown type or wrong length */
  uint8_t missed_replies;     /* consecutive periods without a new reply */
  uint8_t late_replies;       /* replies to an older ENCODER than the latest, wraps at 2^8 */
} stagelink_encoder;

typedef struct stagelink_drive {
  uint16_t answered_seq; /* SEQ of the ENCODER frame this answers */
  int16_t voltage_mv[STAGELINK_AXES];
  uint8_t flags; /* STAGELINK_DRIVE_* */
} stagelink_drive;

typedef struct stagelink_clear_fault {
  uint16_t mask; /* STAGELINK_ST_FAULT_* bits to clear */
} stagelink_clear_fault;

/* Builders: write one whole frame into out (capacity out_size) and return its length in bytes, or
 * 0 when out_size is too small. */
size_t stagelink_build_hello(uint8_t* out, size_t out_size, uint16_t seq, const stagelink_hello* m);
size_t stagelink_build_info(uint8_t* out, size_t out_size, uint16_t seq, const stagelink_info* m);
size_t stagelink_build_encoder(uint8_t* out, size_t out_size, uint16_t seq, const stagelink_encoder* m);
size_t stagelink_build_drive(uint8_t* out, size_t out_size, uint16_t seq, const stagelink_drive* m);
size_t stagelink_build_clear_fault(uint8_t* out, size_t out_size, uint16_t seq, const stagelink_clear_fault* m);
size_t stagelink_build_stop(uint8_t* out, size_t out_size, uint16_t seq);

/* Payload decoders: p points at LEN bytes of a frame whose type was checked. */
void stagelink_decode_hello(const uint8_t* p, stagelink_hello* m);
void stagelink_decode_info(const uint8_t* p, stagelink_info* m);
void stagelink_decode_encoder(const uint8_t* p, stagelink_encoder* m);
void stagelink_decode_drive(const uint8_t* p, stagelink_drive* m);
void stagelink_decode_clear_fault(const uint8_t* p, stagelink_clear_fault* m);

/* A frame the parser accepted (valid CRC, known type, matching length). */
typedef struct stagelink_frame {
  uint8_t type;
  uint8_t length;
  uint16_t seq;
  uint8_t payload[STAGELINK_MAX_PAYLOAD];
} stagelink_frame;

/* Byte-at-a-time parser. On a bad CRC, an unknown type or a wrong length it drops the candidate
 * frame, counts it, and rescans the bytes after that candidate's SYNC, so a real frame that started
 * inside garbage is still found. Counters wrap at 2^32. */
typedef struct stagelink_parser {
  uint8_t buf[STAGELINK_MAX_FRAME];
  size_t fill;
  uint32_t frames_ok;
  uint32_t crc_errors;
  uint32_t framing_errors;  /* unknown type or LEN not the type's length */
  uint32_t bytes_discarded; /* bytes skipped while hunting for SYNC */
} stagelink_parser;

void stagelink_parser_init(stagelink_parser* p);

/* Feeds one byte. Returns 1 and fills *out when this byte completed a valid frame, else 0. */
int stagelink_parser_push(stagelink_parser* p, uint8_t byte, stagelink_frame* out);

#ifdef __cplusplus
}
#endif

#endif /* STAGELINK_FRAME_H */
