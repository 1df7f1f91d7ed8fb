#include "hexdual/detail/buffer.hpp"

#include <cstdlib>
#include <sys/mman.h>

namespace hexdual::detail {

namespace {
constexpr std::size_t huge_page = std::size_t{1} << 21;
constexpr std::size_t large = 2 * huge_page;
} // namespace

void* allocate_large(std::size_t bytes) {
    if (bytes < large) {
        if (void* p = std::malloc(bytes == 0 ? 1 : bytes))
            return p;
        throw std::bad_alloc();
    }
    const std::size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
    void* p = std::aligned_alloc(huge_page, rounded);
    if (!p)
        throw std::bad_alloc();
    ::madvise(p, rounded, MADV_HUGEPAGE); // a hint: without THP the memory works the same
    return p;
}

void deallocate_large(void* p, std::size_t) noexcept {
    std::free(p);
}

} // namespace hexdual::detail
