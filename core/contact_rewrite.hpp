#pragma once
// Rewrites a key-sorted contact list in place with the next step's keys (ascending), keeping the
// tangential spring of every key found again: the narrowphase's spring carry. While the keys come
// as the list had them, each entry stays where it is with its spring. When they differ, old
// entries are read by a merge; one that a new entry would overwrite before it is read is saved
// in a queue first, so only the entries between the write and the read position are ever copied
// (the whole rest of the list used to be, from the first changed key on).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact.hpp"

namespace rods {

// A tangential spring by its contact's key: what a contact carries from one step to the next.
struct SpringRecord {
  std::uint64_t key;
  double xi_x, xi_y;
};

// Record: Contact (the serial stepper's and the tests') or ContactState (the graph stepper's lists).
template <class Record>
class ContactRewriter {
 public:
  // `contacts`: last step's list (sorted by key); `queue`: scratch, cleared here.
  ContactRewriter(std::vector<Record>& contacts, std::vector<SpringRecord>& queue)
      : contacts_(contacts), queue_(queue), old_count_(contacts.size()) {
    queue_.clear();
  }

  // The entry for the next key: its key and spring set (the old spring of that key, or zero);
  // the caller fills in the rest.
  Record& place(std::uint64_t key) {
    if (read_ == write_ && write_ < old_count_ && contacts_[write_].key == key) {
      ++read_;
      return contacts_[write_++];
    }
    return placeChanged(key);
  }

  // Cuts the list to the entries placed; true when every key came at its old index and the
  // count is unchanged (lists indexed by contact still hold).
  bool finish() {
    contacts_.resize(write_);
    return !changed_ && write_ == old_count_;
  }

 private:
  // Out of line, so that place()'s common path stays small enough to inline.
  [[gnu::noinline]] Record& placeChanged(std::uint64_t key);

  std::vector<Record>& contacts_;
  std::vector<SpringRecord>& queue_;  // old entries [read_, min(write_, old_count_)), overwritten
  std::size_t queue_head_ = 0;
  const std::size_t old_count_;
  std::size_t read_ = 0;   // first old entry not yet merged
  std::size_t write_ = 0;  // next entry to write
  bool changed_ = false;
};

extern template class ContactRewriter<Contact>;
extern template class ContactRewriter<ContactState>;

}  // namespace rods
