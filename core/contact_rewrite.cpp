#include "contact_rewrite.hpp"

namespace rods {

template <class Record>
Record& ContactRewriter<Record>::placeChanged(std::uint64_t key) {
  changed_ = true;
  // The old entry at read_: in the queue if its slot was written over, else still in place.
  auto old = [&]() -> SpringRecord {
    if (read_ < write_) return queue_[queue_head_];
    const Record& c = contacts_[read_];
    return {c.key, c.xi_x, c.xi_y};
  };
  auto consume = [&] {
    if (read_ < write_) ++queue_head_;
    ++read_;
  };
  while (read_ < old_count_ && old().key < key) consume();  // keys that vanished
  double xi_x = 0.0, xi_y = 0.0;
  if (read_ < old_count_) {
    const SpringRecord r = old();
    if (r.key == key) {
      xi_x = r.xi_x;
      xi_y = r.xi_y;
      consume();
    }
  }
  // Writing at write_ overwrites an old entry not yet read: save it first (in key order).
  if (write_ < old_count_ && write_ >= read_) {
    const Record& c = contacts_[write_];
    queue_.push_back({c.key, c.xi_x, c.xi_y});
  }
  // Drop the read front now and then, so the queue holds about what is pending, not all it saw.
  if (queue_head_ == queue_.size()) {
    queue_.clear();
    queue_head_ = 0;
  } else if (queue_head_ >= 256 && 2 * queue_head_ >= queue_.size()) {
    queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(queue_head_));
    queue_head_ = 0;
  }
  if (write_ >= contacts_.size()) {
    // Grow by an eighth, not the library's doubling: the list is the stepper's largest buffer,
    // and it grows only while the deposit does (a few dozen times in a run).
    if (contacts_.size() == contacts_.capacity()) contacts_.reserve(contacts_.size() + contacts_.size() / 8 + 64);
    contacts_.emplace_back();
  }
  Record& c = contacts_[write_++];
  c.key = key;
  c.xi_x = xi_x;
  c.xi_y = xi_y;
  return c;
}

template class ContactRewriter<Contact>;
template class ContactRewriter<ContactState>;

}  // namespace rods
