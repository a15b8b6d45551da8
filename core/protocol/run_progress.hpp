#pragma once
// What a deposition carries besides the world: the protocol's clocks and the output bookkeeping
// a checkpoint stores to continue as if the run had never stopped.
#include <cstdint>
#include <string>

namespace rods {

struct RunProgress {
  std::string run_id;              // ties checkpoints to their run file
  int feeder_inserted = 0;
  std::string feeder_random;       // generator state (std::mt19937_64 text form)
  double feed_end_time = -1;       // time of the last insertion (-1: still feeding)
  // When the relaxation clock started (-1: not yet): the first series row after the last
  // insertion with no rod in flight (every rod touching something), or the landing deadline.
  double landed_time = -1;
  double ke_ref = -1;              // peak KE/rod since landed_time
  // Time of the newest insertion: the feed's stall guard (stop.feed_stall_time; format 3; older
  // checkpoints take their own time, so the guard's clock restarts there).
  double last_insertion_time = 0;
  double ke = 0;                   // KE/rod at the last series row
  double wall_seconds = 0;         // wall time of all sessions up to the checkpoint
  double energy_in = 0;            // KE + PE of every rod when inserted (the energy guard)
  std::uint64_t series_rows = 0;   // rows of /series written up to the checkpoint
  std::uint64_t snapshots = 0;     // snapshots written up to the checkpoint
};

}  // namespace rods
