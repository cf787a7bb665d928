emaphm_add_library(NAME twin DEPS emaphm::ema emaphm::validation emaphm::core
                   PRIVATE_DEPS Ceres::ceres)
