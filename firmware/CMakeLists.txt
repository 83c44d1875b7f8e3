# Device-side code in portable C (no heap, no OS); the host build serves the tests and the
# emulator, scripts/check-firmware cross-compiles the same sources for a Cortex-M4.
add_subdirectory(stagelink)
