#pragma once
// A midphase for MuJoCo 2.2's collision pipeline. Its broadphase pairs bodies by bounding spheres
// (the room, or the world body, with every body), and its only geom-level test before the
// narrowphase is the bounding sphere: a 6 m wall's sphere holds the whole kitchen, so every arm
// link met every wall in MPR each step. The midphase tests the geoms' oriented boxes first
// (separating axes, grown by the contact margin) and drops pairs that cannot touch. It only drops
// pairs whose narrowphase would return no contact, so a step is the same to the bit with or
// without it (tests/twin/midphase_test.cpp).

#include <mujoco/mujoco.h>

#include <vector>

namespace scooter::twin {

/// MuJoCo's contact filter callback (1 discards the pair): MuJoCo 2.2's own filter, which a
/// callback replaces (compatible contype/conaffinity, not one weld body, not parent and child
/// unless one is the world), then the oriented-box test.
int midphaseFilter(const mjModel* m, mjData* d, int geom1, int geom2);

/// Installs (or removes) midphaseFilter as mjcb_contactfilter, for every model in the process:
/// for the tests that compare.
void useMidphase(bool on);

/// While alive, midphaseFilter on this thread also drops every pair that does not have exactly one
/// geom on a marked body (`marked`: one flag per body): for a probe that asks only what the robot
/// touches (World::probeScooterAt), not what rests on what.
class OnlyPairsAcross {
 public:
  explicit OnlyPairsAcross(const std::vector<char>& marked);
  ~OnlyPairsAcross();
  OnlyPairsAcross(const OnlyPairsAcross&) = delete;
  OnlyPairsAcross& operator=(const OnlyPairsAcross&) = delete;

 private:
  const char* previous_;
};

/// Installs it the first time it is called, and never again (so a test's useMidphase(false)
/// holds): what twin::World's constructor calls.
void installMidphase();

}  // namespace scooter::twin
