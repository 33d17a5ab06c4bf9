#include "mscale/engine/tile_scheduler.h"

#include <tbb/parallel_pipeline.h>
#include <tbb/task_group.h>

#include <memory>

namespace mscale::engine {

void PipelineScheduler::run(const std::vector<size_t>& tiles, TileSteps& steps) {
  // At most `tilesInFlight_` tiles are alive at once, which bounds memory by construction.
  // The tiles between the first and the last filter are owned here, not by the pipeline: when
  // a signal or an error cancels it, TBB drops the items in flight, and they must still be
  // freed (LeakSanitizer found each interrupted run leaving a tile's points and records behind).
  std::vector<std::unique_ptr<TileWork>> inFlight(tiles.size());
  size_t next = 0;
  tbb::parallel_pipeline(
      tilesInFlight_,
      tbb::make_filter<void, size_t>(tbb::filter_mode::serial_in_order,
                                     [&](tbb::flow_control& fc) -> size_t {
                                       if (next >= tiles.size() || interrupter_.requested()) {
                                         fc.stop();
                                         return 0;
                                       }
                                       const size_t slot = next++;
                                       inFlight[slot] = std::make_unique<TileWork>();
                                       runToItsEnd([&] { steps.load(tiles[slot], *inFlight[slot]); });
                                       return slot;
                                     }) &
          tbb::make_filter<size_t, size_t>(tbb::filter_mode::parallel,
                                           [&](size_t slot) -> size_t {
                                             steps.compute(*inFlight[slot]);
                                             return slot;
                                           }) &
          tbb::make_filter<size_t, void>(tbb::filter_mode::serial_in_order, [&](size_t slot) {
            const std::unique_ptr<TileWork> done = std::move(inFlight[slot]);
            // A signal or another tile's error cancels the pipeline, and with it every parallel
            // loop nested in the steps, which then ends early without an exception. TBB runs no
            // filter of a cancelled pipeline; one begun just before the cancellation sees it
            // here, and its tile, perhaps cut short, is not committed (--resume computes it).
            if (tbb::is_current_task_group_canceling()) return;
            // A commit once begun runs to its end: cut short (its sort of the ids, its gathers),
            // it would journal the tile with records in the wrong rows.
            runToItsEnd([&] { steps.commit(*done); });
          }));
}

}  // namespace mscale::engine
