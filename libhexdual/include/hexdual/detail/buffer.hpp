// Buffer<T>: a std::vector for the kernel's large flat arrays. It default-initialises on
// resize() (no memset of memory written in full right after), and blocks of 4 MiB or more are
// 2 MiB-aligned and offered to the kernel as transparent huge pages, which cuts the page faults
// of a fresh million-hex topology by orders of magnitude.
#pragma once

#include <cstddef>
#include <memory>
#include <new>
#include <vector>

namespace hexdual::detail {

void* allocate_large(std::size_t bytes);
void deallocate_large(void* p, std::size_t bytes) noexcept;

template <class T>
class huge_page_allocator {
public:
    using value_type = T;
    huge_page_allocator() = default;
    template <class U>
    huge_page_allocator(const huge_page_allocator<U>&) noexcept {}
    T* allocate(std::size_t n) { return static_cast<T*>(allocate_large(n * sizeof(T))); }
    void deallocate(T* p, std::size_t n) noexcept { deallocate_large(p, n * sizeof(T)); }
    template <class U>
    friend bool operator==(const huge_page_allocator&, const huge_page_allocator<U>&) {
        return true;
    }
};

template <class T, class A = huge_page_allocator<T>>
class default_init_allocator : public A {
    using traits = std::allocator_traits<A>;

public:
    template <class U>
    struct rebind {
        using other = default_init_allocator<U, typename traits::template rebind_alloc<U>>;
    };
    using A::A;
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        traits::construct(static_cast<A&>(*this), p, std::forward<Args>(args)...);
    }
};

template <class T>
using Buffer = std::vector<T, default_init_allocator<T>>;

} // namespace hexdual::detail
