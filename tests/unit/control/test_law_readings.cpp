// The readings of the law (issue 11), each against numbers worked out by hand from the
// paper's equations with the defaults of design.md §2: d_min = 3 m, t_r = 1 s, b = 0.2 m/s²,
// Δt = 1 s, a(1.0 m/s) = 0.08 m/s², robot length 0.5 m. At v = 1 m/s the objective control
// area ends at 3 + 1 + 1/0.4 = 6.5 m, and the free speed is 1.08 m/s.

#include <gtest/gtest.h>

#include "control/control_law.hpp"
#include "support/one_robot.hpp"

namespace jamlab::control {
namespace {

using jamlab::testing::kRobotLength;
using jamlab::testing::kTight;
using jamlab::testing::One;
using jamlab::testing::Sensed;

One decide(Law law, const ControlParameters& p, const Sensed& s) {
  return jamlab::testing::decideOne(ControlLaw(law, p, kRobotLength, 1.0), s);
}

ControlParameters centre() {
  ControlParameters p;
  p.inter_robot_distance = InterRobotDistance::centre;
  return p;
}

TEST(ReadingNames, RoundTrip) {
  for (auto r : {InterRobotDistance::bumper, InterRobotDistance::centre}) {
    InterRobotDistance back{};
    ASSERT_TRUE(parseInterRobotDistance(interRobotDistanceName(r), back));
    EXPECT_EQ(back, r);
  }
  for (auto r : {DamperTrigger::stopped_leader, DamperTrigger::stopped_ahead, DamperTrigger::congested_leader,
                 DamperTrigger::braking_leader}) {
    DamperTrigger back{};
    ASSERT_TRUE(parseDamperTrigger(damperTriggerName(r), back));
    EXPECT_EQ(back, r);
  }
  StoppedReference reference{};
  EXPECT_TRUE(parseStoppedReference("room", reference));
  EXPECT_EQ(reference, StoppedReference::room);
  ObjectiveArea area{};
  EXPECT_TRUE(parseObjectiveArea("removed", area));
  EXPECT_EQ(area, ObjectiveArea::removed);
  for (auto r : {MovingDamperModes::mode_three, MovingDamperModes::modes_two_and_three}) {
    MovingDamperModes back{};
    ASSERT_TRUE(parseMovingDamperModes(movingDamperModesName(r), back));
    EXPECT_EQ(back, r);
  }
  DamperTrigger unknown{};
  EXPECT_FALSE(parseDamperTrigger("ahead", unknown));
}

// Bumper gap 6.2 m at 1 m/s: inside the objective area (6.5 m) bumper to bumper, outside it
// centre to centre (6.7 m).
TEST(InterRobotDistance, CentreMovesTheModeTwoBoundary) {
  const One bumper = decide(Law::previous, {}, {1.0, 6.2, 1.0});
  EXPECT_EQ(bumper.mode, 2);
  EXPECT_NEAR(bumper.command, 1.0 - 1.0 / (2.0 * 3.2), kTight);  // v²/(2·room) = 0.15625 < b
  const One centred = decide(Law::previous, centre(), {1.0, 6.2, 1.0});
  EXPECT_EQ(centred.mode, 3);
  EXPECT_NEAR(centred.command, 1.08, kTight);
}

// Bumper gap 2.8 m from rest: mode 1 bumper to bumper; 3.3 m centre to centre is outside
// d_min, and at rest the objective area ends at d_min, so mode 3 starts at a(0) = 0.05.
TEST(InterRobotDistance, CentreMovesTheModeOneBoundary) {
  EXPECT_EQ(decide(Law::acc1, {}, {0.0, 2.8, 0.0}).mode, 1);
  const One centred = decide(Law::acc1, centre(), {0.0, 2.8, 0.0});
  EXPECT_EQ(centred.mode, 3);
  EXPECT_NEAR(centred.command, 0.05, kTight);
}

// Eq. (1) behind a stopped leader 8 m (bumper) ahead: D = 1/8, or 1/8.5 centre to centre.
TEST(InterRobotDistance, CentreIsTheDamperDistanceToo) {
  const One bumper = decide(Law::acc1, {}, {1.0, 8.0, 0.0});
  EXPECT_NEAR(bumper.stickiness, 1.0 / 8.0, kTight);
  EXPECT_NEAR(bumper.command, 1.08 - 1.0 / 8.0, kTight);
  const One centred = decide(Law::acc1, centre(), {1.0, 8.0, 0.0});
  EXPECT_NEAR(centred.stickiness, 1.0 / 8.5, kTight);
  EXPECT_NEAR(centred.command, 1.08 - 1.0 / 8.5, kTight);
}

// Leader moving 20 m ahead, the first stopped robot 30 m ahead along the path: eq. (1) with
// D = 1/30 (1/30.5 centre to centre), bounded by (3) = 1/Δt + a/v = 1.08, far above.
TEST(DamperTrigger, StoppedAheadUsesThePathDistance) {
  ControlParameters p;
  p.trigger = DamperTrigger::stopped_ahead;
  const One ahead = decide(Law::acc1, p, {1.0, 20.0, 1.0, 30.0});
  EXPECT_EQ(ahead.mode, 3);
  EXPECT_EQ(ahead.damper, Damper::stopped);
  EXPECT_NEAR(ahead.stickiness, 1.0 / 30.0, kTight);
  EXPECT_NEAR(ahead.command, 1.08 - 1.0 / 30.0, kTight);
  p.inter_robot_distance = InterRobotDistance::centre;
  EXPECT_NEAR(decide(Law::acc1, p, {1.0, 20.0, 1.0, 30.0}).stickiness, 1.0 / 30.5, kTight);
  // Nobody stopped ahead: no damper; the literal trigger ignores the observation.
  EXPECT_EQ(decide(Law::acc1, p, {1.0, 20.0, 1.0}).damper, Damper::none);
  EXPECT_NEAR(decide(Law::acc1, {}, {1.0, 20.0, 1.0, 30.0}).command, 1.08, kTight);
  // ACC (II) keeps its own rule: no damper behind a leader as fast as the robot.
  EXPECT_EQ(decide(Law::acc2, p, {1.0, 20.0, 1.0, 30.0}).damper, Damper::none);
}

// Leader at 0.6 m/s, 20 m ahead, that decided in mode 2: eq. (2) with D = 1, relative speed
// 0.4: 1.08 − 0.4 = 0.68 (bound (4) = 1/0.4 + 0.08/0.4 = 2.7).
TEST(DamperTrigger, CongestedLeaderGivesEquationTwoWithDOne) {
  ControlParameters p;
  p.trigger = DamperTrigger::congested_leader;
  for (int mode : {1, 2}) {
    const One congested = decide(Law::acc1, p, {1.0, 20.0, 0.6, kNoLeader, mode});
    EXPECT_EQ(congested.damper, Damper::moving);
    EXPECT_NEAR(congested.stickiness, 1.0, kTight);
    EXPECT_NEAR(congested.command, 0.68, kTight);
  }
  // A leader in mode 3 (or unknown, 0) is not congested; nor is one faster than the robot.
  EXPECT_NEAR(decide(Law::acc1, p, {1.0, 20.0, 0.6, kNoLeader, 3}).command, 1.08, kTight);
  EXPECT_NEAR(decide(Law::acc1, p, {1.0, 20.0, 0.6, kNoLeader, 0}).command, 1.08, kTight);
  EXPECT_NEAR(decide(Law::acc1, p, {0.5, 20.0, 0.6, kNoLeader, 2}).command, 0.55, kTight);
  // A stopped leader still gives eq. (1): D = 1/20.
  EXPECT_NEAR(decide(Law::acc1, p, {1.0, 20.0, 0.0, kNoLeader, 2}).stickiness, 1.0 / 20.0, kTight);
  // The literal trigger ignores the leader's mode.
  EXPECT_NEAR(decide(Law::acc1, {}, {1.0, 20.0, 0.6, kNoLeader, 2}).command, 1.08, kTight);
}

// A leader 20 m ahead at 0.6 m/s that slowed by 0.1 m/s over the last step is braking: eq. (2)
// with D = 1, 1.08 − 1·(1 − 0.6) = 0.68, as for a congested one. The threshold is
// braking_deceleration·Δt = 0.001 m/s by default: 0.0009 m/s is not braking, 0.001 is.
TEST(DamperTrigger, BrakingLeaderGivesEquationTwoFromTheLeadersSpeedDrop) {
  ControlParameters p;
  p.trigger = DamperTrigger::braking_leader;
  Sensed braking{1.0, 20.0, 0.6};
  braking.leader_speed_drop = 0.1;
  const One damped = decide(Law::acc1, p, braking);
  EXPECT_EQ(damped.damper, Damper::moving);
  EXPECT_NEAR(damped.stickiness, 1.0, kTight);
  EXPECT_NEAR(damped.command, 0.68, kTight);
  braking.leader_speed_drop = 0.0009;
  EXPECT_NEAR(decide(Law::acc1, p, braking).command, 1.08, kTight);
  braking.leader_speed_drop = 0.001;
  EXPECT_NEAR(decide(Law::acc1, p, braking).command, 0.68, kTight);
  // A leader speeding up (negative drop) is not braking; nor does a braking leader slow a
  // robot that is not the faster (0.5 m/s: free speed 0.55).
  braking.leader_speed_drop = -0.05;
  EXPECT_NEAR(decide(Law::acc1, p, braking).command, 1.08, kTight);
  EXPECT_NEAR(decide(Law::acc1, p, {0.5, 20.0, 0.6, kNoLeader, 0, 0.1}).command, 0.55, kTight);
  // A raised threshold: 0.05 m/s² needs a drop of 0.05 m/s.
  p.braking_deceleration = 0.05;
  EXPECT_NEAR(decide(Law::acc1, p, {1.0, 20.0, 0.6, kNoLeader, 0, 0.04}).command, 1.08, kTight);
  EXPECT_NEAR(decide(Law::acc1, p, {1.0, 20.0, 0.6, kNoLeader, 0, 0.05}).command, 0.68, kTight);
  // The previous control and the literal trigger ignore the drop.
  EXPECT_NEAR(decide(Law::previous, p, {1.0, 20.0, 0.6, kNoLeader, 0, 0.1}).command, 1.08, kTight);
  EXPECT_NEAR(decide(Law::acc1, {}, {1.0, 20.0, 0.6, kNoLeader, 0, 0.1}).command, 1.08, kTight);
  // Inside the objective area with it removed, the braking-leader damper replaces mode 2:
  // 5 m < 6.5 m, mode 3 with 1.08 − 1·(1 − 0.5) = 0.58; kept, mode 2 brakes.
  p.braking_deceleration = 1e-3;
  p.objective_area = ObjectiveArea::removed;
  const One removed = decide(Law::acc1, p, {1.0, 5.0, 0.5, kNoLeader, 0, 0.1});
  EXPECT_EQ(removed.mode, 3);
  EXPECT_NEAR(removed.command, 0.58, kTight);
  p.objective_area = ObjectiveArea::kept;
  EXPECT_EQ(decide(Law::acc1, p, {1.0, 5.0, 0.5, kNoLeader, 0, 0.1}).mode, 2);
}

// Leader 5 m ahead at 0.5 m/s, the robot at 1 m/s: mode 2 brakes at min(b, 1/(2·2)) = 0.2 to
// 0.8. With eq. (2) in mode 2 too, a = −0.2: 1 − 0.2 − 1·(1 − 0.5) = 0.3, D = 1. Behind a
// leader at 0.1 m/s, bound (4) = (1 − 0.2)/(1 − 0.1) = 0.889 caps D, and the speed is exactly 0.
TEST(MovingDamperModes, ModeTwoAddsEquationTwoToItsBraking) {
  const One literal = decide(Law::acc2, {}, {1.0, 5.0, 0.5});
  EXPECT_EQ(literal.mode, 2);
  EXPECT_EQ(literal.damper, Damper::none);
  EXPECT_NEAR(literal.command, 0.8, kTight);
  ControlParameters p;
  p.moving_damper_modes = MovingDamperModes::modes_two_and_three;
  const One damped = decide(Law::acc2, p, {1.0, 5.0, 0.5});
  EXPECT_EQ(damped.mode, 2);
  EXPECT_EQ(damped.damper, Damper::moving);
  EXPECT_NEAR(damped.stickiness, 1.0, kTight);
  EXPECT_NEAR(damped.command, 0.3, kTight);
  const One bounded = decide(Law::acc2, p, {1.0, 5.0, 0.1});
  EXPECT_NEAR(bounded.stickiness, 0.8 / 0.9, kTight);
  EXPECT_NEAR(bounded.command, 0.0, kTight);
  // Not behind a faster leader, nor under the laws without eq. (2), nor in mode 1.
  EXPECT_NEAR(decide(Law::acc2, p, {1.0, 5.0, 1.2}).command, 0.8, kTight);
  EXPECT_NEAR(decide(Law::acc1, p, {1.0, 5.0, 0.5}).command, 0.8, kTight);
  EXPECT_NEAR(decide(Law::previous, p, {1.0, 5.0, 0.5}).command, 0.8, kTight);
  EXPECT_EQ(decide(Law::acc2, p, {1.0, 2.9, 0.5}).damper, Damper::none);
  // Mode 3 is as before: 1.08 − 1·(1 − 0.5) = 0.58 with the leader 20 m ahead.
  EXPECT_NEAR(decide(Law::acc2, p, {1.0, 20.0, 0.5}).command, 0.58, kTight);
}

// Stopped leader 8 m ahead: D = 1/(8 − 3) = 0.2 instead of 1/8; for ACC (II) too.
TEST(StoppedReference, RoomIsTheDistanceLeftToDmin) {
  ControlParameters p;
  p.stopped_reference = StoppedReference::room;
  for (Law law : {Law::acc1, Law::acc2}) {
    const One room = decide(law, p, {1.0, 8.0, 0.0});
    EXPECT_EQ(room.damper, Damper::stopped);
    EXPECT_NEAR(room.stickiness, 0.2, kTight);
    EXPECT_NEAR(room.command, 0.88, kTight);
  }
  // With no room left (gap = d_min, the area removed so mode 3 holds), D is the bound (3),
  // 1/Δt + a/v = 1.08, which takes the speed to exactly 0.
  p.objective_area = ObjectiveArea::removed;
  const One none_left = decide(Law::acc1, p, {1.0, 3.0, 0.0});
  EXPECT_EQ(none_left.mode, 3);
  EXPECT_NEAR(none_left.stickiness, 1.08, kTight);
  EXPECT_NEAR(none_left.command, 0.0, kTight);
}

// Stopped leader 5 m ahead at 1 m/s: mode 2 would brake at min(b, 1/(2·2)) = 0.2 to 0.8;
// with the area removed, mode 3 with eq. (1): D = 1/5, 1.08 − 0.2 = 0.88 (D = 1/2 with the
// room reference: 0.58). Inside d_min mode 1 keeps precedence.
TEST(ObjectiveArea, RemovedSkipsModeTwoNotModeOne) {
  const One kept = decide(Law::acc1, {}, {1.0, 5.0, 0.0});
  EXPECT_EQ(kept.mode, 2);
  EXPECT_NEAR(kept.command, 0.8, kTight);
  ControlParameters p;
  p.objective_area = ObjectiveArea::removed;
  for (Law law : {Law::acc1, Law::acc2}) {
    const One removed = decide(law, p, {1.0, 5.0, 0.0});
    EXPECT_EQ(removed.mode, 3);
    EXPECT_EQ(removed.damper, Damper::stopped);
    EXPECT_NEAR(removed.command, 0.88, kTight);
  }
  const One inside = decide(Law::acc1, p, {1.0, 2.9, 0.0});
  EXPECT_EQ(inside.mode, 1);
  EXPECT_NEAR(inside.command, 0.8, kTight);
  p.stopped_reference = StoppedReference::room;
  EXPECT_NEAR(decide(Law::acc1, p, {1.0, 5.0, 0.0}).command, 0.58, kTight);
}

TEST(ObjectiveArea, RemovedOnlyWhileSuchADamperActs) {
  ControlParameters p;
  p.objective_area = ObjectiveArea::removed;
  // The previous control has no damper; a moving leader triggers none under stopped_leader;
  // ACC (II)'s moving-leader damper does not remove the area.
  EXPECT_EQ(decide(Law::previous, p, {1.0, 5.0, 0.0}).mode, 2);
  EXPECT_EQ(decide(Law::acc1, p, {1.0, 5.0, 0.5}).mode, 2);
  EXPECT_EQ(decide(Law::acc2, p, {1.0, 5.0, 0.5}).mode, 2);
  // ACC (I)'s congested-leader damper does: mode 3, 1.08 − 1·(1 − 0.5) = 0.58.
  p.trigger = DamperTrigger::congested_leader;
  const One congested = decide(Law::acc1, p, {1.0, 5.0, 0.5, kNoLeader, 2});
  EXPECT_EQ(congested.mode, 3);
  EXPECT_EQ(congested.damper, Damper::moving);
  EXPECT_NEAR(congested.command, 0.58, kTight);
  // A stopped robot further ahead behind a moving immediate leader does not.
  p.trigger = DamperTrigger::stopped_ahead;
  EXPECT_EQ(decide(Law::acc1, p, {1.0, 5.0, 0.5, 12.0}).mode, 2);
}

// robot.sensing_range = 10 m: a leader whose inter-robot distance exceeds the range is not
// seen, as if there were none (mode 3, no damper); at the range itself it is.
TEST(SensingRange, ALeaderBeyondTheRangeIsNoLeader) {
  ControlParameters p;
  p.sensing_range = 10.0;
  // ACC (II) behind a slower robot: 1.08 − 1·(1 − 0.5) = 0.58 within range, 1.08 beyond.
  EXPECT_NEAR(decide(Law::acc2, p, {1.0, 10.0, 0.5}).command, 0.58, kTight);
  const One unseen = decide(Law::acc2, p, {1.0, 10.5, 0.5});
  EXPECT_EQ(unseen.mode, 3);
  EXPECT_EQ(unseen.damper, Damper::none);
  EXPECT_NEAR(unseen.command, 1.08, kTight);
  // ACC (I) behind a stopped robot 12 m away: D = 1/12 without a range, none with 10 m.
  EXPECT_NEAR(decide(Law::acc1, {}, {1.0, 12.0, 0.0}).command, 1.08 - 1.0 / 12.0, kTight);
  EXPECT_NEAR(decide(Law::acc1, p, {1.0, 12.0, 0.0}).command, 1.08, kTight);
  // Measured as the laws measure distance: centre to centre adds the 0.5 m robot length.
  ControlParameters c = centre();
  c.sensing_range = 10.0;
  EXPECT_EQ(decide(Law::acc2, c, {1.0, 9.5, 0.5}).damper, Damper::moving);
  EXPECT_EQ(decide(Law::acc2, c, {1.0, 9.6, 0.5}).damper, Damper::none);
}

// The safety modes see no farther: with a 5 m range the previous control at 1 m/s ignores a
// stopped robot 6 m ahead (inside its 6.5 m objective area) until it is within 5 m, then
// mode 2 brakes at min(b, 1²/(2·2)) = 0.2 m/s².
TEST(SensingRange, ModesOneAndTwoSeeNoFarther) {
  ControlParameters p;
  p.sensing_range = 5.0;
  const One far = decide(Law::previous, p, {1.0, 6.0, 0.0});
  EXPECT_EQ(far.mode, 3);
  EXPECT_NEAR(far.command, 1.08, kTight);
  const One near = decide(Law::previous, p, {1.0, 5.0, 0.0});
  EXPECT_EQ(near.mode, 2);
  EXPECT_NEAR(near.command, 0.8, kTight);
  EXPECT_EQ(decide(Law::previous, p, {1.0, 2.0, 0.0}).mode, 1);
}

// damper.trigger = stopped_ahead: a stopped robot farther than the range is not seen either.
TEST(SensingRange, StoppedRobotAheadBeyondTheRangeIsNotSeen) {
  ControlParameters p;
  p.trigger = DamperTrigger::stopped_ahead;
  EXPECT_NEAR(decide(Law::acc1, p, {1.0, 8.0, 1.0, 12.0}).command, 1.08 - 1.0 / 12.0, kTight);
  p.sensing_range = 10.0;
  const One unseen = decide(Law::acc1, p, {1.0, 8.0, 1.0, 12.0});
  EXPECT_EQ(unseen.damper, Damper::none);
  EXPECT_NEAR(unseen.command, 1.08, kTight);
}

}  // namespace
}  // namespace jamlab::control
