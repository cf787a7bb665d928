// Compiles tests/support/test_pch.h once into the precompiled header the tests reuse
// (EMAPHM_TEST_PCH, cmake/EmaphmHelpers.cmake); linked with gtest_main it is an empty test
// program. Intentionally empty.
