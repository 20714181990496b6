#pragma once
// Vectors whose storage starts on a 64-byte boundary: the AVX-512 kernels load whole cache lines
// (a source's 64-byte record, a 64-byte table interval) with aligned loads.
#include <cstddef>
#include <new>
#include <vector>

namespace sonodem {

template <class T>
struct Aligned64 {
  using value_type = T;
  Aligned64() = default;
  template <class U>
  Aligned64(const Aligned64<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{64})); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t{64}); }
  template <class U>
  bool operator==(const Aligned64<U>&) const { return true; }
};

template <class T>
using AlignedVector = std::vector<T, Aligned64<T>>;

}  // namespace sonodem
