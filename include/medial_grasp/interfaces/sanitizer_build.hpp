#pragma once

/// @file
/// Whether the including translation unit is compiled with AddressSanitizer (clang's
/// `-fsanitize=address` or gcc's). Tests use it to run lighter workloads in the sanitizer build
/// (scripts/sanitize), where the instrumented code runs 3-20 times slower: the same code paths and
/// assertions on smaller problems, so that the whole suite fits the CI budget. Production code
/// must not depend on it.

#if defined(__SANITIZE_ADDRESS__)
#define MEDIAL_GRASP_ADDRESS_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MEDIAL_GRASP_ADDRESS_SANITIZED 1
#endif
#endif
#ifndef MEDIAL_GRASP_ADDRESS_SANITIZED
#define MEDIAL_GRASP_ADDRESS_SANITIZED 0
#endif

namespace medial_grasp {

/// True in a translation unit compiled with AddressSanitizer.
inline constexpr bool kAddressSanitized = MEDIAL_GRASP_ADDRESS_SANITIZED != 0;

/// `light` in a translation unit compiled with AddressSanitizer, `full` otherwise: the size of a
/// test workload (sample counts, simulated seconds, repetitions).
template <typename T>
constexpr T full_or_sanitized(T full, T light) {
  return kAddressSanitized ? light : full;
}

}  // namespace medial_grasp
