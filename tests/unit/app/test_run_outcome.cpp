// When a run that did its laps still counts as failed: collisions or teleports the
// experiment does not allow. (SUMO runs with teleporting off, so no real run makes one.)

#include <gtest/gtest.h>

#include "app/run_experiment.hpp"

namespace jamlab::app {
namespace {

SafetyEvents withEvents(long long collisions, long long teleports) { return {collisions, teleports}; }

TEST(DisallowedEvents, NoneHappenedNothingToSay) {
  EXPECT_EQ(disallowedEvents(config::RunSettings{}, withEvents(0, 0)), "");
}

TEST(DisallowedEvents, CollisionsAndTeleportsFailUnlessAllowed) {
  config::RunSettings strict;
  EXPECT_EQ(disallowedEvents(strict, withEvents(3, 0)), "3 collisions, and allow_collisions is false");
  EXPECT_EQ(disallowedEvents(strict, withEvents(0, 2)), "2 teleports, and allow_teleports is false");

  config::RunSettings collisions_allowed;
  collisions_allowed.allow_collisions = true;
  EXPECT_EQ(disallowedEvents(collisions_allowed, withEvents(3, 0)), "");
  EXPECT_EQ(disallowedEvents(collisions_allowed, withEvents(3, 2)), "2 teleports, and allow_teleports is false");

  config::RunSettings teleports_allowed;
  teleports_allowed.allow_teleports = true;
  EXPECT_EQ(disallowedEvents(teleports_allowed, withEvents(0, 2)), "");
  EXPECT_EQ(disallowedEvents(teleports_allowed, withEvents(1, 2)), "1 collision, and allow_collisions is false");
}

}  // namespace
}  // namespace jamlab::app
