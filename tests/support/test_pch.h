// The precompiled header shared by every test executable when EMAPHM_TEST_PCH is on
// (cmake/EmaphmHelpers.cmake): the third-party and standard headers most test files parse.
// Only headers outside the project, so no test depends on it for its own includes: every test
// file still includes what it uses, and the default build (no PCH) checks that.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
