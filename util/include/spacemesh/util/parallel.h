// A parallel loop over an index range whose errors are those of the serial loop.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace spacemesh {

// Runs body(n) for every n in [0, count), on up to `threads` threads (0: all hardware threads),
// each taking one contiguous block in increasing order. Ranges below `min_per_thread` per thread
// run serially. If bodies throw, the exception rethrown is that of the lowest-numbered block
// that threw, and within a block each thread stops at its first throw, so the caller sees
// exactly the error a serial loop would have reported first. `body` must be safe to call
// concurrently for different n.
template <typename Body>
void parallel_for(size_t count, const Body& body, unsigned threads = 0,
                  size_t min_per_thread = 4096) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(
      std::min<size_t>(threads, std::max<size_t>(1, count / std::max<size_t>(1, min_per_thread))));
  if (threads <= 1) {
    for (size_t n = 0; n < count; ++n) body(n);
    return;
  }
  std::vector<std::exception_ptr> errors(threads);
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (unsigned k = 0; k < threads; ++k)
    pool.emplace_back([&, k] {
      const size_t first = count * k / threads, last = count * (k + 1) / threads;
      try {
        for (size_t n = first; n < last; ++n) body(n);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    });
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace spacemesh
