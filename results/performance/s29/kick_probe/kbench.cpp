#include <chrono>
#include <cstdio>
#include <cstddef>
#include <vector>
#include <random>
struct Vec3 { double x, y, z; };
void kick_spheres(Vec3* __restrict v, const Vec3* __restrict f, const double* __restrict im, Vec3* __restrict l,
                  const Vec3* __restrict t, const Vec3* __restrict ii, Vec3* __restrict om, std::size_t n, double h);
[[gnu::noinline]] void kick_scalar(Vec3* v, const Vec3* f, const double* im, Vec3* l, const Vec3* t, const Vec3* ii, Vec3* om, std::size_t n, double h) {
  for (std::size_t k = 0; k < n; ++k) {
    if (im[k] == 0.0) continue;
    const double s = im[k] * h;
    v[k].x += f[k].x * s; v[k].y += f[k].y * s; v[k].z += f[k].z * s;
    const Vec3& inv_i = ii[k];
    if (inv_i.x == inv_i.y) {
      l[k].x += t[k].x * h; l[k].y += t[k].y * h; l[k].z += t[k].z * h;
      if (inv_i.z == inv_i.x) { om[k] = {inv_i.x * l[k].x, inv_i.x * l[k].y, inv_i.x * l[k].z}; continue; }
    }
  }
}
int main() {
  const std::size_t n = 4000;
  std::vector<Vec3> v(n), f(n), l(n), t(n), ii(n), om(n); std::vector<double> im(n);
  std::mt19937 r(1); std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t k = 0; k < n; ++k) { v[k] = {u(r), u(r), u(r)}; f[k] = {u(r), u(r), u(r)}; t[k] = {u(r), u(r), u(r)}; l[k] = {u(r),u(r),u(r)}; im[k] = 1.0 + u(r); double a = 2 + u(r); ii[k] = {a, a, a}; }
  // a big buffer to stream between calls (evict to L2/L3 like the step does)
  std::vector<double> junk(1 << 18);
  for (int mode = 0; mode < 2; ++mode) {
    double best = 1e9;
    for (int rep = 0; rep < 200; ++rep) {
      for (auto& j : junk) j += 1.0;
      auto a = std::chrono::steady_clock::now();
      if (mode == 0) kick_scalar(v.data(), f.data(), im.data(), l.data(), t.data(), ii.data(), om.data(), n, 1e-9);
      else kick_spheres(v.data(), f.data(), im.data(), l.data(), t.data(), ii.data(), om.data(), n, 1e-9);
      double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
      if (s < best) best = s;
    }
    std::printf("mode %d best %.2f us (%.2f ns/body)\n", mode, best * 1e6, best * 1e9 / n);
  }
}
