mtp_core_library(NAME optics
  SOURCES CameraModel.cpp
  DEPS mtp::target opencv_core opencv_imgproc)
