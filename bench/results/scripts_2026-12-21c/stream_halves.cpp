#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>
#include <pthread.h>
constexpr int K = 6;
struct Set { std::vector<double> a[3][K], f[3]; };
void run(double* __restrict r0, double* __restrict r1, double* __restrict r2, double* __restrict r3,
         double* __restrict r4, double* __restrict r5, const double* __restrict force, int b, int e) {
  const double c0=0.1,c1=0.2,c2=1,c3=0.3,c4=0.4,c5=0.5;
  for (int i = b; i < e; ++i) { const double delta = 1e-9*force[i] - r2[i]; r0[i]+=c0*delta; r1[i]+=c1*delta; r2[i]+=c2*delta; r3[i]+=c3*delta; r4[i]+=c4*delta; r5[i]+=c5*delta; }
}
void rrun(double* __restrict r0, double* __restrict r1, double* __restrict r2, double* __restrict r3,
         double* __restrict r4, double* __restrict r5, const double* __restrict force, int b, int e) {
  const double c0=0.1,c1=0.2,c2=1,c3=0.3,c4=0.4,c5=0.5;
  for (int i = e - 1; i >= b; --i) { const double delta = 1e-9*force[i] - r2[i]; r0[i]+=c0*delta; r1[i]+=c1*delta; r2[i]+=c2*delta; r3[i]+=c3*delta; r4[i]+=c4*delta; r5[i]+=c5*delta; }
}
void rcorrect(Set& s, int b, int e) { for (int d = 0; d < 3; ++d) rrun(s.a[d][0].data(),s.a[d][1].data(),s.a[d][2].data(),s.a[d][3].data(),s.a[d][4].data(),s.a[d][5].data(), s.f[d].data(), b, e); }
void correct(Set& s, int b, int e) { for (int d = 0; d < 3; ++d) run(s.a[d][0].data(),s.a[d][1].data(),s.a[d][2].data(),s.a[d][3].data(),s.a[d][4].data(),s.a[d][5].data(), s.f[d].data(), b, e); }
std::vector<std::vector<double>> pads;
void init(Set& s, int n) {
  if (getenv("PAD")) { for (int d = 0; d < 3; ++d) { for (int k = 0; k < K; ++k) { s.a[d][k].assign(n, 1.0); pads.emplace_back(atoi(getenv("PAD")), 0.0);} s.f[d].assign(n, 0.5); pads.emplace_back(atoi(getenv("PAD")), 0.0);} return; } for (int d = 0; d < 3; ++d) { for (int k = 0; k < K; ++k) s.a[d][k].assign(n, 1.0); s.f[d].assign(n, 0.5); } }
void pin(int c) { cpu_set_t m; CPU_ZERO(&m); CPU_SET(c, &m); pthread_setaffinity_np(pthread_self(), sizeof m, &m); }
int main(int argc, char** argv) {
  const int mode = atoi(argv[1]);  // 0: one thread both halves; 1: two threads halves of one set; 2: two threads separate sets
  const bool barrier = argc > 2 && atoi(argv[2]);
  const int N = 6000, steps = 20000;
  Set one, s0, s1, big1; init(one, N); init(big1, N); init(s0, N / 2); init(s1, N / 2);
  std::atomic<int> go{0}, done{0};
  double tw[2] = {0, 0};
  auto work = [&](int t) {
    if (mode) pin(t);
    for (int s = 0; s < steps; ++s) {
      if (barrier && mode) { while (go.load() < s + 1) {} }
      auto t0 = std::chrono::steady_clock::now();
      if (mode == 0) correct(one, 0, N);
      else if (mode == 1) correct(one, t * N / 2, (t + 1) * N / 2);
      else if (mode == 2) correct(t ? s1 : s0, 0, N / 2);
      else if (mode == 3) correct(t ? big1 : one, 0, N / 2);
      else if (mode == 4) correct(t ? big1 : one, t * N / 2, (t + 1) * N / 2);
      else if (mode == 9) { const int C = atoi(argv[3]); if (t) correct(one, N / 2, N); else for (int e = N / 2; e > 0; e -= C) correct(one, e - C > 0 ? e - C : 0, e); }
      else if (mode == 10) { const int C = atoi(argv[3]); const int lo = t * N / 2, hi = lo + N / 2, mid = (lo + hi) / 2; correct(one, lo, mid); for (int e = hi; e > mid; e -= C) correct(one, e - C > mid ? e - C : mid, e); }
      else if (mode == 11) { const int lo = t * N / 2, hi = lo + N / 2, mid = (lo + hi) / 2; correct(one, lo, mid); rcorrect(one, mid, hi); }
      else if (mode == 12) { const int lo = t * N / 2, hi = lo + N / 2, mid = (lo + hi) / 2; rcorrect(one, mid, hi); correct(one, lo, mid); }
      else if (mode == 7) { if (t) correct(one, N / 2, N); else rcorrect(one, 0, N / 2); }
      else if (mode == 8) { rcorrect(one, t * N / 2, (t + 1) * N / 2); }
      else if (mode == 6) { const int cut = atoi(argv[3]); correct(one, t ? cut : 0, t ? N : cut); }
      else { const int gap = atoi(argv[3]); correct(one, t ? N / 2 + gap : 0, t ? N : N / 2 - gap); }
      tw[t] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (barrier && mode) { done.fetch_add(1); if (t == 0) { while (done.load() < 2 * (s + 1)) {} go.store(s + 2); } }
    }
  };
  go = 1;
  if (mode) { std::thread w(work, 1); work(0); w.join(); }
  else work(0);
  printf("mode %d barrier %d: %.2f / %.2f us per call\n", mode, barrier, 1e6 * tw[0] / steps, 1e6 * tw[1] / steps);
}
