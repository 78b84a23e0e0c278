// Process-wide allocator tuning for the executables (not for the pure
// pipeline library, which leaves the process alone).
#pragma once

namespace pushview {

// glibc serves allocations over 128 KiB with fresh mmap()s and returns them
// on free, so every full-frame cv::Mat (300 KiB at 640x480) page-faults anew:
// measured, this more than doubled the per-frame time (18.5 -> 7.7 ms on
// apple_backlit_01). Keeping such blocks in the heap avoids it. Call once at
// start-up; library users who run the pipeline in a loop may want the same.
void keep_large_buffers_in_heap();

// The other side of keeping them: after a long run of frames the heap holds
// free holes between the few blocks that stay (a bench keeps each scene's
// scores), and its resident size creeps up with the number of frames. This
// returns the free pages of every arena to the system (glibc malloc_trim);
// a bench calls it between scenes so that its memory stays flat.
void release_free_heap_pages();

}  // namespace pushview
