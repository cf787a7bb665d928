// Compiles tests/support/test_pch.h once into the precompiled header the tests reuse
// (EMAPHM_TEST_PCH, cmake/EmaphmHelpers.cmake). Intentionally empty.
