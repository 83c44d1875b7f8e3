# stagelink_frame: the StageLink frame codec (CRC, builders, parser; docs/stagelink.md), shared by
# the device and the host driver (core/hw/StageLinkDriver links it).
# stagelink_device: the device state machine and watchdog on top of it (tests, stage emulator).
# Both are C99 libraries the host links; scripts/check-firmware cross-compiles the same sources.
add_library(stagelink_frame STATIC stagelink_frame.c)
add_library(stagelink_device STATIC stagelink_device.c)
target_link_libraries(stagelink_device PUBLIC stagelink_frame)
foreach(lib stagelink_frame stagelink_device)
  target_include_directories(${lib} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(${lib} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                          POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${lib} PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Werror)
  endif()
endforeach()
