#include <cstddef>
struct Vec3 { double x, y, z; };
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw,avx512cd,prefer-vector-width=512")]]
void kick_spheres(Vec3* __restrict v, const Vec3* __restrict f, const double* __restrict im, Vec3* __restrict l,
                  const Vec3* __restrict t, const Vec3* __restrict ii, Vec3* __restrict om, std::size_t n, double h) {
  for (std::size_t k = 0; k < n; ++k) {
    const double s = im[k] * h;
    const double th = im[k] != 0.0 ? h : 0.0;
    v[k].x += f[k].x * s; v[k].y += f[k].y * s; v[k].z += f[k].z * s;
    const double lx = l[k].x + t[k].x * th, ly = l[k].y + t[k].y * th, lz = l[k].z + t[k].z * th;
    l[k] = {lx, ly, lz};
    const double ia = ii[k].x;
    om[k] = {ia * lx, ia * ly, ia * lz};
  }
}
