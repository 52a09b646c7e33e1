#pragma once
// The harness's one worker pool: runs fn(0) ... fn(count - 1) on `threads`
// threads, each index once, in increasing order of start. The first exception
// stops the pool (indices not yet started are skipped) and its message is
// rethrown as an InputError once every thread has finished.
#include <cstddef>
#include <functional>

namespace mubench {

void ParallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& fn);

}  // namespace mubench
