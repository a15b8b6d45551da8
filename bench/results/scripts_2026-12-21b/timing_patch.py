f='parallel/graph_stepper.cpp'
s=open(f).read()
def rep(old,new):
    global s
    assert s.count(old)==1, old
    s=s.replace(old,new)
rep('''    bodies[self]();
#ifdef RODS_TSAN
    __tsan_release(&tokens[self]);''','''    const auto t0 = std::chrono::steady_clock::now();
    bodies[self]();
    const auto t1 = std::chrono::steady_clock::now();
    node_begin[self] += std::chrono::duration<double>(t0 - step_t0).count();
    node_end[self] += std::chrono::duration<double>(t1 - step_t0).count();
    node_busy[self] += std::chrono::duration<double>(t1 - t0).count();
#ifdef RODS_TSAN
    __tsan_release(&tokens[self]);''')
rep('''  std::vector<std::function<void()>> bodies;
''','''  std::vector<std::function<void()>> bodies;
  std::chrono::steady_clock::time_point step_t0;
  double node_begin[128] = {}, node_end[128] = {}, node_busy[128] = {};
  double step_total = 0; long steps_timed = 0;
  ~Impl() {
    if (!steps_timed || !std::getenv("RODS_TIMING")) return;
    std::fprintf(stderr, "steps %ld  step %.2f us\\n", steps_timed, 1e6 * step_total / steps_timed);
    for (std::size_t k = 0; k < names.size(); ++k)
      std::fprintf(stderr, "%-16s begin %7.2f end %7.2f busy %7.2f us\\n", names[k].c_str(), 1e6 * node_begin[k] / steps_timed,
                   1e6 * node_end[k] / steps_timed, 1e6 * node_busy[k] / steps_timed);
  }
''')
rep('''  m.arena.execute([&] {
#ifdef RODS_TSAN
    __tsan_release(&m.start_token);''','''  m.step_t0 = std::chrono::steady_clock::now();
  m.arena.execute([&] {
#ifdef RODS_TSAN
    __tsan_release(&m.start_token);''')
rep('''  stats_ = st;
  analysis_ = an;''','''  stats_ = st;
  analysis_ = an;
  { const auto t2 = std::chrono::steady_clock::now(); m.step_total += std::chrono::duration<double>(t2 - m.step_t0).count(); ++m.steps_timed; }''')
s='#include <chrono>\n#include <cstdio>\n#include <cstdlib>\n'+s
open(f,'w').write(s)
