#pragma once
// The harness's one worker pool: runs fn(0) ... fn(count - 1) on `threads`
// threads, each index once, in increasing order of start, and (lookahead > 0)
// never more than `lookahead` past the oldest index not yet finished. The
// first exception stops the pool (indices not yet started are skipped) and is
// rethrown as it was once every thread has finished.
#include <cstddef>
#include <functional>

namespace mubench {

void ParallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& fn, std::size_t lookahead = 0);

}  // namespace mubench
