mtp_core_library(NAME target
  SOURCES TargetLayout.cpp
  DEPS mtp::geometry opencv_core opencv_imgproc)
