# stagelink_device: the StageLink frame codec and device state machine (docs/stagelink.md), as a C99
# library the host links (tests, stage emulator, and the host driver's frame codec).
add_library(stagelink_device STATIC stagelink_frame.c stagelink_device.c)
target_include_directories(stagelink_device PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(stagelink_device PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                                  POSITION_INDEPENDENT_CODE ON)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(stagelink_device PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Werror)
endif()
