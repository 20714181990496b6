#pragma once
// The compiled part of the sonodem Python package (pybind11). Each file binds one area of the C++
// library; python/sonodem/*.py adds the pandas and tqdm layer.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <vector>

namespace sonodem::py {

namespace pyb = pybind11;

void bind_case(pyb::module_& m);
void bind_pairs(pyb::module_& m);
void bind_volume(pyb::module_& m);

// A read-only one-dimensional numpy view of v that keeps owner alive (no copy).
template <class T>
pyb::array readonly_view(const std::vector<T>& v, pyb::handle owner) {
  static const T empty{};
  pyb::array a(pyb::dtype::of<T>(), {v.size()}, {sizeof(T)}, v.empty() ? &empty : v.data(), owner);
  pyb::detail::array_proxy(a.ptr())->flags &= ~pyb::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace sonodem::py
