#include "core/particles.hpp"

#include "physics/gas.hpp"

namespace sonodem {

void Particles::reserve(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &radius, &density}) v->reserve(n);
  id.reserve(n);
}

void Particles::push_back(const Vec3& pos, const Vec3& vel, double radius_m, double density_kg_m3,
                          std::int64_t pid) {
  x.push_back(pos.x); y.push_back(pos.y); z.push_back(pos.z);
  vx.push_back(vel.x); vy.push_back(vel.y); vz.push_back(vel.z);
  radius.push_back(radius_m);
  density.push_back(density_kg_m3);
  id.push_back(pid);
}

double Particles::volume(std::size_t i) const { return sphere_volume(radius[i]); }
double Particles::mass(std::size_t i) const { return density[i] * volume(i); }

namespace {
template <class T>
void compact(std::vector<T>& v, const std::vector<char>& flagged) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!flagged[i]) v[out++] = v[i];
  v.resize(out);
}
template <class T>
void apply_order(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& tmp) {
  tmp.resize(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = v[order[k]];
  v.swap(tmp);
}
}  // namespace

void Particles::remove_flagged(const std::vector<char>& flagged) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &radius, &density}) compact(*v, flagged);
  compact(id, flagged);
}

void Particles::permute(const std::vector<std::uint32_t>& order) {
  thread_local std::vector<double> tmp;  // reused: rebuilds permute often
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &radius, &density}) apply_order(*v, order, tmp);
  std::vector<std::int64_t> tmp_id;
  apply_order(id, order, tmp_id);
}

}  // namespace sonodem
