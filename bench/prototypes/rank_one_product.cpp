// Prototype, not part of the build: bench/README.md "Levers that change bits" (eighth session).
// g++ -O3 -march=x86-64-v3 -ffp-contract=off -o rank_one_product rank_one_product.cpp && ./rank_one_product 8000
// Prototype (not froth code): the CG product over bubble pair blocks, stored as 3x3 (today) or as
// rank one (c, n), on a random pattern like the N 8000 phi 0.5 bubble case (~4.1 lubricated pairs
// per particle, partners near i in index order as the cell-sorted list gives).
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>
#include <cmath>
#include <algorithm>
struct Pair { int i, j; };
int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 8000;
  const double per = 4.1;
  std::mt19937_64 rng(1);
  std::vector<Pair> pairs;
  for (int i = 0; i < n; ++i) {
    std::poisson_distribution<int> count(per);
    int k = count(rng);
    for (int m = 0; m < k; ++m) {
      std::uniform_int_distribution<int> off(1, 400);
      int j = (i + off(rng)) % n;
      if (j != i) pairs.push_back({std::min(i, j), std::max(i, j)});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](auto a, auto b) { return a.i < b.i || (a.i == b.i && a.j < b.j); });
  const size_t P = pairs.size();
  std::vector<double> full(9 * P), rank(4 * P), diag(9 * n);
  std::normal_distribution<double> g;
  for (size_t k = 0; k < P; ++k) {
    double v[3] = {g(rng), g(rng), g(rng)}, r = std::sqrt(v[0]*v[0]+v[1]*v[1]+v[2]*v[2]);
    for (auto& x : v) x /= r;
    double c = std::exp(g(rng));
    rank[4*k] = c; rank[4*k+1] = v[0]; rank[4*k+2] = v[1]; rank[4*k+3] = v[2];
    for (int a = 0; a < 3; ++a) for (int b = 0; b < 3; ++b) full[9*k+3*a+b] = -c * v[a] * v[b];
  }
  for (int i = 0; i < n; ++i) for (int a = 0; a < 9; ++a) diag[9*i+a] = (a % 4 == 0) ? 10.0 : 0.1;
  std::vector<double> x(3 * n), y(3 * n);
  for (auto& v : x) v = g(rng);
  auto diag_product = [&] {
    for (int i = 0; i < n; ++i) for (int a = 0; a < 3; ++a) {
      double s = 0; for (int b = 0; b < 3; ++b) s += diag[9*i+3*a+b] * x[3*i+b]; y[3*i+a] = s; }
  };
  auto product_full = [&] {
    diag_product();
    for (size_t k = 0; k < P; ++k) {
      const int i = pairs[k].i, j = pairs[k].j; const double* B = &full[9*k];
      for (int a = 0; a < 3; ++a) {
        y[3*i+a] += B[3*a]*x[3*j] + B[3*a+1]*x[3*j+1] + B[3*a+2]*x[3*j+2];
        y[3*j+a] += B[a]*x[3*i] + B[3+a]*x[3*i+1] + B[6+a]*x[3*i+2];
      }
    }
  };
  auto product_rank = [&] {
    diag_product();
    for (size_t k = 0; k < P; ++k) {
      const int i = pairs[k].i, j = pairs[k].j; const double* R = &rank[4*k];
      const double sj = -R[0] * (R[1]*x[3*j] + R[2]*x[3*j+1] + R[3]*x[3*j+2]);
      const double si = -R[0] * (R[1]*x[3*i] + R[2]*x[3*i+1] + R[3]*x[3*i+2]);
      for (int a = 0; a < 3; ++a) { y[3*i+a] += sj * R[1+a]; y[3*j+a] += si * R[1+a]; }
    }
  };
  auto time = [&](auto f) {
    double best = 1e9;
    for (int rep = 0; rep < 15; ++rep) {
      auto t0 = std::chrono::steady_clock::now();
      for (int it = 0; it < 50; ++it) f();
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 50);
    }
    return best;
  };
  product_full(); std::vector<double> yf = y; product_rank();
  double err = 0; for (int a = 0; a < 3*n; ++a) err = std::max(err, std::abs(y[a] - yf[a]) / (1 + std::abs(yf[a])));
  const double tf = time(product_full), tr = time(product_rank);
  std::printf("N %d pairs %zu: 3x3 %.1f us, rank one %.1f us, ratio %.3f (max rel diff %.1e)\n", n, P, tf*1e6, tr*1e6, tr/tf, err);
}
