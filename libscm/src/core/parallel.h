// One loop over independent items on a few threads: what the atlas and the
// segmentation run per chart. Internal: not installed.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace scm {

/// f(i) for every i in [0, n) on `threads` workers (the calling thread is
/// one). The items must be independent, so that the results do not depend
/// on the thread count. After a failure no new item starts; once every
/// worker has stopped, the exception of the lowest failing item is rethrown,
/// so that the error reported does not depend on timing either.
template <class F>
void parallel_for(std::size_t n, int threads, F&& f) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::vector<std::exception_ptr> failure(n);
  auto work = [&] {
    for (std::size_t i = next++; i < n && !stop; i = next++) {
      try {
        f(i);
      } catch (...) {
        failure[i] = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> pool;
  const std::size_t workers = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, threads)));
  try {
    for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work);
  } catch (...) {
    // No more threads to be had: the ones started and this one do the work.
  }
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : failure)
    if (e) std::rethrow_exception(e);
}

}  // namespace scm
