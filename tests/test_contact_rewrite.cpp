// The in-place rewrite of a contact list (the narrowphase's spring carry) against a plain merge
// of the old and new key lists, on random changes: insertions, deletions, growth and shrinkage.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <set>

#include "contact_rewrite.hpp"
#include "random.hpp"

using namespace rods;

namespace {

std::vector<Contact> listOf(const std::vector<std::uint64_t>& keys) {
  std::vector<Contact> list;
  for (std::uint64_t k : keys) {
    Contact c;
    c.key = k;
    c.xi_x = 0.5 * double(k);  // a spring that names its key
    c.xi_y = -double(k);
    list.push_back(c);
  }
  return list;
}

// Rewrites `old_keys`' list with `new_keys`; checks keys, springs and the returned flag.
void checkRewrite(const std::vector<std::uint64_t>& old_keys, const std::vector<std::uint64_t>& new_keys,
                  std::vector<SpringRecord>& queue) {
  std::vector<Contact> list = listOf(old_keys);
  const std::set<std::uint64_t> had(old_keys.begin(), old_keys.end());
  ContactRewriter rewrite(list, queue);
  for (std::uint64_t k : new_keys) {
    Contact& c = rewrite.place(k);
    c.delta = double(k);  // what the narrowphase fills in
  }
  const bool same = rewrite.finish();
  CHECK(same == (old_keys == new_keys));
  REQUIRE(list.size() == new_keys.size());
  for (std::size_t i = 0; i < new_keys.size(); ++i) {
    const std::uint64_t k = new_keys[i];
    INFO("entry " << i << " key " << k);
    CHECK(list[i].key == k);
    CHECK(list[i].delta == double(k));
    const bool kept = had.count(k) > 0;
    CHECK(list[i].xi_x == (kept ? 0.5 * double(k) : 0.0));
    CHECK(list[i].xi_y == (kept ? -double(k) : 0.0));
  }
}

}  // namespace

TEST_CASE("the in-place rewrite keeps the spring of every key found again", "[contacts]") {
  std::vector<SpringRecord> queue;
  SECTION("hand-made cases") {
    checkRewrite({}, {}, queue);
    checkRewrite({}, {1, 2, 3}, queue);
    checkRewrite({1, 2, 3}, {}, queue);
    checkRewrite({1, 2, 3}, {1, 2, 3}, queue);
    checkRewrite({2, 4, 6}, {1, 2, 3, 4, 5, 6, 7}, queue);  // an insertion before each old key
    checkRewrite({1, 2, 3, 4, 5, 6, 7}, {2, 4, 6}, queue);  // every other one gone
    checkRewrite({1, 2, 3}, {0, 1, 2, 3}, queue);           // one in front: all shift by one
    checkRewrite({5, 6, 7}, {1, 2, 3, 4}, queue);           // nothing in common
  }
  SECTION("random changes to lists of up to 2000 keys") {
    Random rng(7);
    for (int trial = 0; trial < 300; ++trial) {
      const int n = static_cast<int>(rng.uniform(0, 2000));
      std::set<std::uint64_t> old_set;
      while (static_cast<int>(old_set.size()) < n) old_set.insert(static_cast<std::uint64_t>(rng.uniform(1, 1e5)));
      // Keep each key with probability p_keep, add new keys at rate p_add (long runs of both).
      const double p_keep = rng.uniform(0.0, 1.0), p_add = rng.uniform(0.0, 0.5);
      std::set<std::uint64_t> new_set;
      for (std::uint64_t k : old_set)
        if (rng.uniform() < p_keep) new_set.insert(k);
      const int added = static_cast<int>(p_add * n) + static_cast<int>(rng.uniform(0, 20));
      for (int a = 0; a < added; ++a) new_set.insert(static_cast<std::uint64_t>(rng.uniform(1, 1e5)));
      INFO("trial " << trial << ": " << old_set.size() << " -> " << new_set.size() << " keys");
      checkRewrite({old_set.begin(), old_set.end()}, {new_set.begin(), new_set.end()}, queue);
    }
  }
  SECTION("the queue holds about what is pending, not every entry it saw") {
    std::vector<std::uint64_t> old_keys, new_keys{0};  // one insertion in front: all shift
    for (std::uint64_t k = 1; k <= 100000; ++k) old_keys.push_back(k);
    new_keys.insert(new_keys.end(), old_keys.begin(), old_keys.end());
    checkRewrite(old_keys, new_keys, queue);
    CHECK(queue.capacity() < 2000);
  }
}
