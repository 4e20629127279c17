// The one installed EpisodeObserver.
#include "observer.hpp"

#include <atomic>

namespace wmaze::experiment {

namespace {
std::atomic<EpisodeObserver*> installed_observer{nullptr};
thread_local ObservedUnit this_thread_unit{};
}  // namespace

void set_episode_observer(EpisodeObserver* observer) noexcept { installed_observer.store(observer); }
void set_observed_unit(ObservedUnit unit) noexcept { this_thread_unit = unit; }
ObservedUnit observed_unit() noexcept { return this_thread_unit; }

EpisodeObserver* episode_observer() noexcept { return installed_observer.load(std::memory_order_acquire); }

}  // namespace wmaze::experiment
