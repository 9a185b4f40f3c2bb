// Which sanitizer a test is built under, for GCC (__SANITIZE_ADDRESS__, __SANITIZE_THREAD__)
// and clang (__has_feature), which spell it differently: CI's sanitizer stages use clang-14.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define IMUWB_UNDER_ASAN 1
#endif
#if defined(__SANITIZE_THREAD__)
#define IMUWB_UNDER_TSAN 1
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer) && !defined(IMUWB_UNDER_ASAN)
#define IMUWB_UNDER_ASAN 1
#endif
#if __has_feature(thread_sanitizer) && !defined(IMUWB_UNDER_TSAN)
#define IMUWB_UNDER_TSAN 1
#endif
#endif
