// A regular cubic test lattice: nx x ny x nz elements at spacing h, one beam to
// each of the 6 axis neighbours (a Voronoi tessellation of a cubic grid has
// exactly those faces, of area h^2).  Independent of the Voronoi builder, so the
// integrator tests do not depend on voro++.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace dbm_test {

struct grid_lattice {
  struct site {
    int i, j;
    double A_voronoi, radius;
  };
  std::vector<Eigen::Vector3d> position;
  std::vector<double> mass, inertia, radius;
  std::vector<site> beams;
  int nx, ny, nz;
  double h;

  int index(int x, int y, int z) const { return x + nx * (y + ny * z); }

  grid_lattice(int nx_, int ny_, int nz_, double h_ = 1e-3, double density = 2400,
               double r_mu = 0.6)
      : nx(nx_), ny(ny_), nz(nz_), h(h_) {
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          position.emplace_back(x * h, y * h, z * h);
          const double m = density * h * h * h;
          mass.push_back(m);
          radius.push_back(0.5 * h);
          inertia.push_back(0.4 * m * 0.62 * h * 0.62 * h);  // sphere of the cell volume
        }
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          const int i = index(x, y, z);
          if (x + 1 < nx) beams.push_back({i, index(x + 1, y, z), h * h, r_mu * 0.5 * h});
          if (y + 1 < ny) beams.push_back({i, index(x, y + 1, z), h * h, r_mu * 0.5 * h});
          if (z + 1 < nz) beams.push_back({i, index(x, y, z + 1), h * h, r_mu * 0.5 * h});
        }
  }
};

}  // namespace dbm_test
