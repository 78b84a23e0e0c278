// glibc allocator tuning (see process_tuning.hpp).
#include "core/process_tuning.hpp"

#include <malloc.h>

namespace pushview {

void keep_large_buffers_in_heap() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

void release_free_heap_pages() { malloc_trim(0); }

}  // namespace pushview
