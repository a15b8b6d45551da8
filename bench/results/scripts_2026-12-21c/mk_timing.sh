#!/bin/bash
# copies main's working graph_stepper.cpp/integrator.hpp into timing2 (at main's HEAD) and instruments it
set -e
cd /work/scratch/timing2
git checkout -q -- . && git checkout -q --detach $(git -C /work/main rev-parse HEAD)
cp /work/main/parallel/graph_stepper.cpp parallel/ && cp /work/main/core/integrator.hpp core/
/usr/bin/python3 ../timing_patch.py
/usr/bin/python3 - <<'PY'
f='parallel/graph_stepper.cpp'
s=open(f).read()
s=s.replace('''    node_busy[self] += std::chrono::duration<double>(t1 - t0).count();''','''    node_busy[self] += std::chrono::duration<double>(t1 - t0).count();
    samples[self].push_back(std::chrono::duration<double>(t1 - t0).count());''')
s=s.replace('''  double node_begin[128] = {}, node_end[128] = {}, node_busy[128] = {};''','''  double node_begin[128] = {}, node_end[128] = {}, node_busy[128] = {};
  std::vector<double> samples[128];''')
s=s.replace('''      std::fprintf(stderr, "%-16s begin %7.2f end %7.2f busy %7.2f us\\n", names[k].c_str(), 1e6 * node_begin[k] / steps_timed,
                   1e6 * node_end[k] / steps_timed, 1e6 * node_busy[k] / steps_timed);''','''    { auto& v = samples[k]; std::sort(v.begin(), v.end()); auto q = [&](double f) { return v.empty() ? 0.0 : 1e6 * v[size_t(f * (v.size() - 1))]; };
      std::fprintf(stderr, "%-16s begin %7.2f end %7.2f busy %7.2f us  p10 %6.2f p50 %6.2f p90 %6.2f\\n", names[k].c_str(), 1e6 * node_begin[k] / steps_timed,
                   1e6 * node_end[k] / steps_timed, 1e6 * node_busy[k] / steps_timed, q(0.1), q(0.5), q(0.9)); }''')
open(f,'w').write(s)
PY
cd build && cmake --build . -j2 --target step_bed 2>&1 | grep -E " error|Built target step_bed"
