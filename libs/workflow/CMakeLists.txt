# Campaigns: the one library over ema and diagnosis (and the design model they are linked to),
# and the run-to-failure trajectories that drive the degradation laws from simulated runs.
# The fault-insertion store is SQLite (Debian libsqlite3-dev).
find_package(SQLite3 REQUIRED)
emaphm_add_library(NAME workflow DEPS emaphm::ema emaphm::diagnosis emaphm::design
                   emaphm::prognostics emaphm::degradation emaphm::core
                   PRIVATE_DEPS SQLite::SQLite3)
