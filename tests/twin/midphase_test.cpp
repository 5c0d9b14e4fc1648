// The midphase (midphase.hpp) drops only pairs MuJoCo's narrowphase would find apart: checked on
// random poses of every pair of primitive shapes, and on a table of 30 settling objects with the
// arm sweeping through them, where a step must come out the same to the bit. Label: physics.

#include "scooter/twin/midphase.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "scooter/twin/world.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::twin {
namespace {

/// Two free bodies with one geom each, `type1` and `type2`, with this margin.
mjModel* pairModel(const std::string& type1, const std::string& type2, double margin) {
  auto geom = [&](const std::string& type, const char* size) {
    return "<geom type=\"" + type + "\" size=\"" + size + "\" margin=\"" + std::to_string(margin) +
           "\"/>";
  };
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "midphase_pair.xml";
  std::ofstream(file) << "<mujoco><worldbody>"
                      << "<body name=\"a\"><freejoint/>" << geom(type1, "0.05 0.08 0.03")
                      << "</body>"
                      << "<body name=\"b\"><freejoint/>" << geom(type2, "0.04 0.02 0.06")
                      << "</body>"
                      << "</worldbody></mujoco>";
  char error[1000] = "";
  mjModel* m = mj_loadXML(file.string().c_str(), nullptr, error, sizeof error);
  EXPECT_NE(m, nullptr) << error;
  return m;
}

void randomPose(std::mt19937_64& rng, mjtNum* qpos) {
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::normal_distribution<double> n(0, 1);
  for (int k = 0; k < 3; ++k) qpos[k] = u(rng);
  double q[4] = {n(rng), n(rng), n(rng), n(rng)};
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int k = 0; k < 4; ++k) qpos[3 + k] = q[k] / norm;
}

TEST(Midphase, DropsOnlyPairsTheNarrowphaseFindsApart) {
  const std::vector<std::string> types = {"sphere", "capsule", "ellipsoid", "cylinder", "box"};
  std::mt19937_64 rng(7);
  useMidphase(false);  // the narrowphase's own verdict below
  for (std::size_t i = 0; i < types.size(); ++i)
    for (std::size_t j = i; j < types.size(); ++j)
      for (double margin : {0.0, 0.02}) {
        SCOPED_TRACE(types[i] + " - " + types[j] + ", margin " + std::to_string(margin));
        mjModel* m = pairModel(types[i], types[j], margin);
        ASSERT_NE(m, nullptr);
        mjData* d = mj_makeData(m);
        int dropped = 0, touching = 0, wrong = 0;
        for (int k = 0; k < 4000; ++k) {
          randomPose(rng, d->qpos);
          randomPose(rng, d->qpos + 7);
          mj_kinematics(m, d);
          mj_collision(m, d);
          touching += d->ncon > 0;
          if (midphaseFilter(m, d, 0, 1)) ++dropped, wrong += d->ncon > 0;
        }
        EXPECT_EQ(wrong, 0) << "dropped pairs the narrowphase found in contact";
        EXPECT_GT(dropped, 300) << "the boxes never separated the pair";  // it does its work
        EXPECT_GT(touching, 300) << "the poses never brought the pair together";
        mj_deleteData(d);
        mj_deleteModel(m);
      }
  useMidphase(true);
}

/// Every catalogue object dropped in a grid on the 46 cm table (sleeping off, so they all stay in
/// the solver), the arm sweeping over and into them; the state after `seconds`.
std::vector<mjtNum> settleAndSweep(const std::shared_ptr<const SceneModel>& scene, double seconds,
                                   int* contacts) {
  World world(scene);
  world.setSleeping(false);
  const Surface& table = scene->surface("table46");
  const auto& objects = scene->objects();
  for (std::size_t i = 0; i < objects.size(); ++i)
    world.placeOnSurface(objects[i].spec.name, table, -0.5 + 0.17 * (i % 6), -0.2 + 0.1 * (i / 6),
                         0.4 * i);
  wire::JointTrajectory sweep;
  const wire::ArmVector home = homeConfiguration();
  const wire::ArmVector reach = (wire::ArmVector() << 0, -1.0, 1.9, -2.5, -1.5708, 0).finished();
  sweep.points = {{0.0, home, wire::ArmVector::Zero()},
                  {seconds / 2, reach, wire::ArmVector::Zero()},
                  {seconds, home, wire::ArmVector::Zero()}};
  world.executeTrajectory(sweep);
  *contacts = world.data()->ncon;
  const mjData* d = world.data();
  std::vector<mjtNum> state(d->qpos, d->qpos + world.model()->nq);
  state.insert(state.end(), d->qvel, d->qvel + world.model()->nv);
  return state;
}

TEST(Midphase, ASettlingTableWithTheArmInItStepsTheSameToTheBit) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene =
      SceneModel::load(wire::projectRoot() / "scenes" / "isolation.xml", catalogue.objects());
  int contacts_on = 0, contacts_off = 0;
  useMidphase(true);
  const std::vector<mjtNum> on = settleAndSweep(scene, 2.0, &contacts_on);
  useMidphase(false);
  const std::vector<mjtNum> off = settleAndSweep(scene, 2.0, &contacts_off);
  useMidphase(true);
  EXPECT_GT(contacts_on, 30);  // the objects rest on the table and on each other
  EXPECT_EQ(contacts_on, contacts_off);
  ASSERT_EQ(on.size(), off.size());
  EXPECT_EQ(std::memcmp(on.data(), off.data(), on.size() * sizeof(mjtNum)), 0);
}

TEST(Midphase, OnlyPairsAcrossKeepsExactlyTheContactsOfTheMarkedBodiesWithTheRest) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene =
      SceneModel::load(wire::projectRoot() / "scenes" / "isolation.xml", catalogue.objects());
  World world(scene);
  world.setSleeping(false);
  const Surface& table = scene->surface("table46");
  const auto& objects = scene->objects();
  for (std::size_t i = 0; i < 8; ++i)  // side by side, touching in pairs
    world.placeOnSurface(objects[i].spec.name, table, -0.3 + 0.075 * i, 0.0, 0.0);
  ASSERT_TRUE(world.stepFor(0.5));
  const mjModel* m = world.model();
  mjData* d = world.data();
  auto contacts = [&] {
    mj_collision(m, d);
    std::vector<std::pair<int, int>> out;
    for (int i = 0; i < d->ncon; ++i) out.emplace_back(d->contact[i].geom1, d->contact[i].geom2);
    return out;
  };
  const auto all = contacts();
  for (std::size_t i = 0; i < 8; ++i) {
    SCOPED_TRACE(objects[i].spec.name);
    std::vector<char> marked(m->nbody, 0);
    marked[objects[i].body] = 1;
    std::vector<std::pair<int, int>> expected;
    for (const auto& c : all)
      if ((m->geom_bodyid[c.first] == objects[i].body) !=
          (m->geom_bodyid[c.second] == objects[i].body))
        expected.push_back(c);
    EXPECT_FALSE(expected.empty());  // it rests on the table
    const OnlyPairsAcross across(marked);
    EXPECT_EQ(contacts(), expected);
  }
  EXPECT_EQ(contacts(), all);  // and gone with its scope
}

}  // namespace
}  // namespace scooter::twin
