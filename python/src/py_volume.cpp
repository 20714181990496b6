// Volume runs: the command line's VolumeRun, stepped from Python with the GIL released and
// Ctrl-C honoured between steps.
#include <chrono>

#include "bindings.hpp"
#include "cases/volume.hpp"
#include "cases/volume_run.hpp"
#include "io/checkpoint.hpp"

namespace sonodem::py {

namespace {

// Steps until target_step (or the end of the run), or until max_wall_s of wall time has passed,
// so that Python can update a progress bar. The GIL is released for up to 10 ms of steps at a
// time; PyErr_CheckSignals then raises KeyboardInterrupt between two steps, the state intact.
std::int64_t advance(VolumeRun& run, std::int64_t target_step, double max_wall_s) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const std::int64_t target = std::min(target_step, run.total_steps());
  auto steps = [&] { return run.sim().counters().steps; };
  while (steps() < target) {
    {
      pyb::gil_scoped_release release;
      const auto slice_end = clock::now() + std::chrono::milliseconds(10);
      do run.step();
      while (steps() < target && clock::now() < slice_end);
    }
    if (PyErr_CheckSignals() != 0) throw pyb::error_already_set();
    if (std::chrono::duration<double>(clock::now() - start).count() >= max_wall_s) break;
  }
  return steps();
}

template <class T>
pyb::cpp_function view_of(const std::vector<T> Particles::*member) {
  return pyb::cpp_function([member](pyb::object self) {
    const VolumeRun& run = self.cast<const VolumeRun&>();
    return readonly_view(run.sim().particles().*member, self);
  });
}

}  // namespace

void bind_volume(pyb::module_& m) {
  pyb::class_<VolumeRun>(m, "VolumeRun")
      .def_static("start", &VolumeRun::start, pyb::arg("case"), pyb::arg("dir"))
      .def_static("resume", &VolumeRun::resume, pyb::arg("case"), pyb::arg("dir"), pyb::arg("t_end") = "")
      .def("advance", &advance, pyb::arg("target_step"), pyb::arg("max_wall_s") = 0.1)
      .def("checkpoint", [](VolumeRun& r) {
        pyb::gil_scoped_release release;
        r.checkpoint();
      })
      .def("write_info", &VolumeRun::write_info, pyb::arg("status"))
      .def("flush", &VolumeRun::flush)
      .def("state_hash", [](const VolumeRun& r) { return state_hash(r.sim()); })
      .def_property_readonly("complete", &VolumeRun::complete)
      .def_property_readonly("dir", [](const VolumeRun& r) { return r.dir().string(); })
      .def_property_readonly("case", [](const VolumeRun& r) { return r.def(); })
      .def_property_readonly("time", [](const VolumeRun& r) { return r.sim().time(); })
      .def_property_readonly("dt", [](const VolumeRun& r) { return r.sim().dt(); })
      .def_property_readonly("steps", [](const VolumeRun& r) { return r.sim().counters().steps; })
      .def_property_readonly("total_steps", &VolumeRun::total_steps)
      .def_property_readonly("merges", [](const VolumeRun& r) { return r.sim().counters().merges; })
      .def_property_readonly("count", [](const VolumeRun& r) { return r.sim().particles().size(); })
      .def_property_readonly("box_edge_m", [](const VolumeRun& r) { return volume_geometry(r.def()).edge_m; })
      .def_property_readonly("x", view_of(&Particles::x))
      .def_property_readonly("y", view_of(&Particles::y))
      .def_property_readonly("z", view_of(&Particles::z))
      .def_property_readonly("vx", view_of(&Particles::vx))
      .def_property_readonly("vy", view_of(&Particles::vy))
      .def_property_readonly("vz", view_of(&Particles::vz))
      .def_property_readonly("radius", view_of(&Particles::radius))
      .def_property_readonly("density", view_of(&Particles::density))
      .def_property_readonly("id", view_of(&Particles::id));
}

}  // namespace sonodem::py
