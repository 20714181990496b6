#pragma once
// Binary serialisation of plain values and vectors for checkpoints (same machine, same build).
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace sonodem {

template <class T>
void write_value(std::ostream& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void read_value(std::istream& in, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (!in.read(reinterpret_cast<char*>(&v), sizeof(T))) throw std::runtime_error("checkpoint is truncated");
}
template <class T>
void write_vector(std::ostream& out, const std::vector<T>& v) {
  write_value(out, static_cast<std::uint64_t>(v.size()));
  if (!v.empty()) out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void read_vector(std::istream& in, std::vector<T>& v) {
  std::uint64_t n = 0;
  read_value(in, n);
  if (n > (std::uint64_t{1} << 34)) throw std::runtime_error("checkpoint is corrupt");
  v.resize(n);
  if (n && !in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
    throw std::runtime_error("checkpoint is truncated");
}

}  // namespace sonodem
