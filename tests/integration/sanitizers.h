#pragma once
// EMAPHM_SKIP_UNDER_SANITIZERS(why) skips a test in the ASan + UBSan build (CI's second pass,
// `scripts/test.sh --asan`). For tests that repeat over long simulated runs library code whose
// own unit tests run under the sanitizers: instrumented, they cost minutes of CI and find
// nothing those unit tests do not. The Release pass always runs them.
#include <gtest/gtest.h>

#if defined(__SANITIZE_ADDRESS__)
#define EMAPHM_SKIP_UNDER_SANITIZERS(why) GTEST_SKIP() << "under the sanitizers: " << why
#else
#define EMAPHM_SKIP_UNDER_SANITIZERS(why) static_cast<void>(0)
#endif
