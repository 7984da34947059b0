/* ThreadSanitizer shim for pthread_mutex_clocklock (LD_PRELOADed by scripts/tsan; see README.md).
 *
 * Clang 14's TSan runtime intercepts pthread_mutex_lock, _trylock and _timedlock, but not glibc's
 * pthread_mutex_clocklock (glibc 2.30+), which libstdc++ uses for std::timed_mutex::try_lock_until
 * and std::recursive_timed_mutex on the steady clock. Debian's Fast DDS 2.9.1 (libfastrtps.so,
 * not instrumented) locks its timed mutexes that way, so TSan saw the unlocks without the locks
 * ("unlock of an unlocked mutex") and lost the happens-before edges those mutexes give. This file
 * forwards to glibc and tells TSan about each lock through its public mutex annotations, as the
 * interceptor of later LLVM releases does. It suppresses nothing. Compiled without sanitizers. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stddef.h>
#include <time.h>

#include <sanitizer/tsan_interface.h>

/* Weak: in a process without the TSan runtime (ctest, sh) the shim only forwards. */
extern void __tsan_mutex_pre_lock(void* addr, unsigned flags) __attribute__((weak));
extern void __tsan_mutex_post_lock(void* addr, unsigned flags, int recursion) __attribute__((weak));

typedef int (*clocklock_fn)(pthread_mutex_t*, clockid_t, const struct timespec*);

int pthread_mutex_clocklock(pthread_mutex_t* mutex, clockid_t clock, const struct timespec* abstime) {
  static clocklock_fn real = NULL;
  if (real == NULL) real = (clocklock_fn)dlsym(RTLD_NEXT, "pthread_mutex_clocklock");
  const int annotate = __tsan_mutex_pre_lock != NULL && __tsan_mutex_post_lock != NULL;
  if (annotate) __tsan_mutex_pre_lock(mutex, __tsan_mutex_try_lock);
  const int result = real(mutex, clock, abstime);
  if (annotate) __tsan_mutex_post_lock(mutex, result == 0 ? __tsan_mutex_try_lock : __tsan_mutex_try_lock_failed, 0);
  return result;
}
