emaphm_add_library(NAME monitor DEPS emaphm::core Eigen3::Eigen)
