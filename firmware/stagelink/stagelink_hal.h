/* StageLink board HAL: the few things the device code needs from a board (docs/stagelink.md,
 * "Wiring"). A board (or the host emulator) fills a stagelink_hal with its functions; the device
 * code never touches registers. Every function is called from the context that calls
 * stagelink_device_tick() / stagelink_device_rx_byte() (they must not preempt each other).
 */
#ifndef STAGELINK_HAL_H
#define STAGELINK_HAL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Board input bits returned by read_inputs; the same bit positions as STAGELINK_ST_LIMIT_* ..
 * STAGELINK_ST_ESTOP_IN in the ENCODER status. A bit is 1 when the condition is active (switch
 * hit, amplifier reports a fault, e-stop pressed), whatever the electrical polarity. */
#define STAGELINK_IN_LIMIT_X_NEG 0x01u
#define STAGELINK_IN_LIMIT_X_POS 0x02u
#define STAGELINK_IN_LIMIT_Y_NEG 0x04u
#define STAGELINK_IN_LIMIT_Y_POS 0x08u
#define STAGELINK_IN_LIMIT_T_NEG 0x10u
#define STAGELINK_IN_LIMIT_T_POS 0x20u
#define STAGELINK_IN_AMP_FAULT 0x40u
#define STAGELINK_IN_ESTOP 0x80u

typedef struct stagelink_hal {
  void* ctx; /* passed back to every function */

  /* Free-running microsecond timer (wraps at 2^32), e.g. a 32-bit timer at 1 MHz. */
  uint32_t (*time_us)(void* ctx);

  /* Quadrature counters of the three axes (X, Y, theta), extended to 32 bits by the board (a 16-bit
   * hardware counter is extended by adding the signed difference since the last read). */
  void (*read_encoders)(void* ctx, int32_t counts[3]);

  /* Limit switches, amplifier fault and e-stop input as STAGELINK_IN_* bits. */
  uint8_t (*read_inputs)(void* ctx);

  /* Sets the three amplifier commands in millivolts (already inside the INFO voltage range) and the
   * amplifiers' enable line. A ±10 V board writes a DAC; a PWM board maps mv to duty and sign.
   * Called once per tick, and at once (outside the tick) when the drive must be zeroed. */
  void (*write_drive)(void* ctx, const int16_t mv[3], int enable);

  /* Queues bytes for the serial/USB/UDP transmitter. Must not block for longer than a period; a
   * whole frame (at most STAGELINK_MAX_FRAME bytes) is passed at once. */
  void (*transmit)(void* ctx, const uint8_t* bytes, size_t n);
} stagelink_hal;

#ifdef __cplusplus
}
#endif

#endif /* STAGELINK_HAL_H */
