// SPDX-License-Identifier: GPL-3.0-or-later
// A stand-in for OpenBLAS's pthread build in the interrupt tests (interrupt_test.cc), loaded
// with LD_PRELOAD: its ELF constructor starts a thread before hevctl's main runs, with the
// default signal mask (SIGINT and SIGTERM not blocked), and the thread only sleeps -- as
// OpenBLAS's worker pool does (blas_thread_init from its constructor). The kernel may hand a
// process-directed signal to that thread, so a cleanup that relies on every thread blocking
// the signals (sigwait) misses it there.
#include <pthread.h>
#include <unistd.h>

namespace {

void* sleep_forever(void* /*unused*/) {
  for (;;) ::pause();
  return nullptr;
}

__attribute__((constructor)) void start_thread_before_main() {
  pthread_t thread;
  if (::pthread_create(&thread, nullptr, sleep_forever, nullptr) == 0) ::pthread_detach(thread);
}

}  // namespace
