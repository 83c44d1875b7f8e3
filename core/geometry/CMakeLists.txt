mtp_core_library(NAME geometry DEPS Eigen3::Eigen mtp::base)
