/* StageLink device side: handshake, per-period ENCODER frames, DRIVE application and the reply
 * watchdog (docs/stagelink.md, "Device state machine"). Portable C99, no heap, no OS.
 *
 * Use: stagelink_device_init() once; stagelink_device_tick() (or stagelink_device_tick_hal()) once
 * per control period from the board's period timer; stagelink_device_rx_byte() for every received
 * byte. Tick and rx_byte must not preempt each other: call both from one context (e.g. a main loop
 * woken by the timer and draining a UART ring buffer), or mask the timer interrupt around rx_byte.
 *
 * Timing contract: the tick of period k samples the encoders and inputs, outputs the drive of the
 * newest accepted DRIVE (which answers ENCODER k-1 when the host is on time), then sends ENCODER k.
 * So a command computed from ENCODER k reaches the amplifiers at tick k+1: a one-period transport
 * delay, fixed and independent of the host's reply jitter. E-stop and faults bypass this and zero
 * the output at once.
 */
#ifndef STAGELINK_DEVICE_H
#define STAGELINK_DEVICE_H

#include <stddef.h>
#include <stdint.h>

#include "stagelink_frame.h"
#include "stagelink_hal.h"

#ifdef __cplusplus
extern "C" {
#endif

#define STAGELINK_DEFAULT_MISSED_REPLY_LIMIT 3u

typedef enum stagelink_device_state {
  STAGELINK_STATE_IDLE = 0,     /* after reset, STOP, or a refused HELLO: no ENCODER frames, drive zero */
  STAGELINK_STATE_STREAMING = 1 /* after an accepted HELLO: one ENCODER frame per tick */
} stagelink_device_state;

/* One period's board sample (what stagelink_device_tick_hal() reads through the HAL). */
typedef struct stagelink_sample {
  uint32_t time_us;
  int32_t counts[STAGELINK_AXES];
  uint8_t inputs; /* STAGELINK_IN_* */
} stagelink_sample;

/* All fields are read-only for the user; they are public so that tests and the emulator can
 * observe the device. */
typedef struct stagelink_device {
  const stagelink_hal* hal;
  stagelink_info info; /* what INFO reports; missed_reply_limit 0 is replaced by the default */
  stagelink_parser parser;
  stagelink_device_state state;

  uint16_t next_seq;      /* SEQ of the next ENCODER frame */
  uint16_t last_sent_seq; /* SEQ of the last ENCODER frame sent (valid when sent_any) */
  int sent_any;           /* an ENCODER frame was sent since the accepted HELLO */

  stagelink_drive drive; /* newest accepted DRIVE (valid when have_drive) */
  int have_drive;
  int new_reply; /* a DRIVE was accepted since the last tick */
  uint8_t missed_replies;

  uint16_t faults; /* latched STAGELINK_ST_FAULT_* bits */
  uint8_t inputs;  /* inputs of the last tick */
  int16_t output_mv[STAGELINK_AXES];
  int output_enabled;
  uint16_t status; /* status word of the last tick (as sent in ENCODER) */

  /* Counters (wrap at 2^32; ENCODER carries the low bits). */
  uint32_t late_replies;      /* accepted DRIVE answering an older ENCODER than the latest */
  uint32_t stale_replies;     /* rejected DRIVE: answers a too old, future or already superseded ENCODER */
  uint32_t unexpected_frames; /* valid frames the device does not take in its state */
  uint32_t refused_hellos;    /* HELLO with another protocol version */
  uint32_t watchdog_trips;

  /* The device's own record of the e-stop DRIVE (ESTOP flag) that latched FAULT_ESTOP last, taken
   * when it zeroed the output: on receipt of the frame's last byte, not at the next tick. ESTOP
   * frames that arrive while FAULT_ESTOP is latched are counted but leave the record alone. */
  uint32_t estops;           /* DRIVE frames with the ESTOP flag received */
  uint32_t estop_time_us;    /* hal->time_us at that receipt (0 when the HAL has no time_us) */
  uint16_t estop_period_seq; /* last_sent_seq at that receipt: the period the output was zeroed in */
} stagelink_device;

/* info: the board's description (protocol_version is forced to STAGELINK_PROTOCOL_VERSION). hal must
 * outlive the device. Leaves the device IDLE with the drive zeroed (written through the HAL). */
void stagelink_device_init(stagelink_device* dev, const stagelink_hal* hal, const stagelink_info* info);

/* Once per control period with this period's sample. */
void stagelink_device_tick(stagelink_device* dev, const stagelink_sample* sample);

/* Reads the sample through the HAL (time_us, read_encoders, read_inputs) and ticks. */
void stagelink_device_tick_hal(stagelink_device* dev);

/* Feeds one received byte; returns the type of the frame it completed and handled, or 0. */
uint8_t stagelink_device_rx_byte(stagelink_device* dev, uint8_t byte);

#ifdef __cplusplus
}
#endif

#endif /* STAGELINK_DEVICE_H */
