// The authored MJCF files compile to the masses, inertias, joints, actuators and options of docs/tasks.md §6-9.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "thor/core/error.h"
#include "thor/envs/mujoco/mujoco_env.h"

namespace thor::envs {
namespace {

constexpr double kRel = 1e-6;
constexpr double kPi = 3.14159265358979323846;

void ExpectRel(double actual, double expected, const std::string& what) {
  EXPECT_NEAR(actual, expected, kRel * std::abs(expected)) << what;
}

struct BodyRow {
  const char* name;
  double mass;
  double inertia[3];
};

void ExpectBodies(const mjModel* m, const std::vector<BodyRow>& rows, double total_mass) {
  double total = 0.0;
  for (const BodyRow& row : rows) {
    const int b = mj_name2id(m, mjOBJ_BODY, row.name);
    ASSERT_GE(b, 0) << row.name;
    ExpectRel(m->body_mass[b], row.mass, std::string(row.name) + " mass");
    for (int k = 0; k < 3; ++k)
      ExpectRel(m->body_inertia[3 * b + k], row.inertia[k], std::string(row.name) + " inertia " + std::to_string(k));
  }
  for (int b = 0; b < m->nbody; ++b) total += m->body_mass[b];
  ExpectRel(total, total_mass, "total mass");
}

void ExpectJoint(const mjModel* m, const char* name, int type, double lo, double hi, bool limited, double damping,
                 double armature) {
  const int j = mj_name2id(m, mjOBJ_JOINT, name);
  ASSERT_GE(j, 0) << name;
  EXPECT_EQ(m->jnt_type[j], type) << name;
  EXPECT_EQ(m->jnt_limited[j], limited ? 1 : 0) << name;
  if (limited) {
    EXPECT_NEAR(m->jnt_range[2 * j], lo, 1e-12) << name;
    EXPECT_NEAR(m->jnt_range[2 * j + 1], hi, 1e-12) << name;
  }
  EXPECT_EQ(m->dof_damping[m->jnt_dofadr[j]], damping) << name;
  EXPECT_EQ(m->dof_armature[m->jnt_dofadr[j]], armature) << name;
}

void ExpectCommonOptions(const mjModel* m, double timestep) {
  EXPECT_EQ(m->opt.timestep, timestep);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  EXPECT_EQ(m->opt.cone, mjCONE_PYRAMIDAL);
  EXPECT_EQ(m->opt.solver, mjSOL_NEWTON);
  EXPECT_EQ(m->opt.iterations, 100);
  EXPECT_EQ(m->opt.tolerance, 1e-8);
  EXPECT_EQ(m->opt.disableflags, 0);
}

TEST(MujocoModelTest, CapsuleFormulaOfTheSpecMatchesTheCompiledCart) {
  // docs/tasks.md §5 (capsules): m = ρπ(r²·2h + 4r³/3); hemispheres m_s = m·4r/(4r + 3L), cylinder m_c = m - m_s
  const double rho = 1000.0, r = 0.1, h = 0.1, length = 2 * h;
  const double m = rho * kPi * (r * r * 2 * h + 4 * r * r * r / 3);
  const double ms = m * 4 * r / (4 * r + 3 * length), mc = m - ms;
  const double transverse = mc * (3 * r * r + length * length) / 12 + 2 * ms * r * r / 5 +
                            ms * length * (3 * r + 2 * length) / 8;
  const double axial = mc * r * r / 2 + 2 * ms * r * r / 5;
  auto model = LoadMujocoModel("inverted_pendulum.xml");
  const int cart = mj_name2id(model.get(), mjOBJ_BODY, "cart");
  ExpectRel(model->body_mass[cart], m, "cart mass");
  ExpectRel(model->body_inertia[3 * cart], transverse, "cart transverse");
  ExpectRel(model->body_inertia[3 * cart + 2], axial, "cart axial");
}

TEST(MujocoModelTest, InvertedPendulum) {
  auto model = LoadMujocoModel("inverted_pendulum.xml");
  const mjModel* m = model.get();
  ExpectBodies(m, {{"cart", 10.47197551, {0.1267109037, 0.1267109037, 0.04817108736}},
                   {"pole", 5.018591641, {0.1887497669, 0.1887497669, 0.00590649631}}},
               15.49056715);
  ExpectCommonOptions(m, 0.02);
  EXPECT_EQ(m->opt.gravity[0], 0.0);
  EXPECT_EQ(m->opt.gravity[2], -9.81);
  ASSERT_EQ(m->nq, 2);
  ExpectJoint(m, "slider", mjJNT_SLIDE, -1, 1, true, 1, 0);
  ExpectJoint(m, "hinge", mjJNT_HINGE, -kPi / 2, kPi / 2, true, 1, 0);
  ASSERT_EQ(m->nu, 1);
  EXPECT_EQ(m->actuator_gear[0], 100.0);
  EXPECT_EQ(m->actuator_ctrllimited[0], 1);
  EXPECT_EQ(m->actuator_ctrlrange[0], -3.0);
  EXPECT_EQ(m->actuator_ctrlrange[1], 3.0);
  // the pole's centre of mass sits at (0.0005, 0, 0.3): the 0.001 tilt of its fromto
  const int pole = mj_name2id(m, mjOBJ_BODY, "pole");
  EXPECT_NEAR(m->body_ipos[3 * pole], 0.0005, 1e-12);
  EXPECT_NEAR(m->body_ipos[3 * pole + 2], 0.3, 1e-12);
  for (int g = 0; g < m->ngeom; ++g) EXPECT_EQ(m->geom_contype[g], 0);
}

TEST(MujocoModelTest, InvertedDoublePendulum) {
  auto model = LoadMujocoModel("inverted_double_pendulum.xml");
  const mjModel* m = model.get();
  ExpectBodies(m, {{"cart", 10.47197551, {0.1267109037, 0.1267109037, 0.04817108736}},
                   {"pole", 4.198738582, {0.1549706698, 0.1549706698, 0.004173927854}},
                   {"pole2", 4.198738582, {0.1549706698, 0.1549706698, 0.004173927854}}},
               18.86945268);
  ExpectCommonOptions(m, 0.01);
  EXPECT_EQ(m->opt.gravity[0], 1e-5);
  EXPECT_EQ(m->opt.gravity[2], -9.81);
  ExpectJoint(m, "slider", mjJNT_SLIDE, -1, 1, true, 0.05, 0);
  ExpectJoint(m, "hinge", mjJNT_HINGE, 0, 0, false, 0.05, 0);
  ExpectJoint(m, "hinge2", mjJNT_HINGE, 0, 0, false, 0.05, 0);
  EXPECT_EQ(m->jnt_margin[mj_name2id(m, mjOBJ_JOINT, "slider")], 0.01);
  EXPECT_EQ(m->actuator_gear[0], 500.0);
  EXPECT_EQ(m->actuator_ctrlrange[0], -1.0);
  EXPECT_EQ(m->actuator_ctrlrange[1], 1.0);
  // the tip is 1.2 above the rail at qpos = 0
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  const int tip = mj_name2id(m, mjOBJ_SITE, "tip");
  ASSERT_GE(tip, 0);
  EXPECT_NEAR(d->site_xpos[3 * tip], 0.0, 1e-12);
  EXPECT_NEAR(d->site_xpos[3 * tip + 2], 1.2, 1e-12);
  mj_deleteData(d);
}

TEST(MujocoModelTest, Swimmer) {
  auto model = LoadMujocoModel("swimmer.xml");
  const mjModel* m = model.get();
  const BodyRow segment = {"", 35.60471674, {3.917566039, 3.917566039, 0.1738347935}};
  BodyRow torso = segment, mid = segment, back = segment;
  torso.name = "torso";
  mid.name = "mid";
  back.name = "back";
  ExpectBodies(m, {torso, mid, back}, 106.8141502);
  ExpectCommonOptions(m, 0.01);
  EXPECT_EQ(m->opt.density, 4000.0);
  EXPECT_EQ(m->opt.viscosity, 0.1);
  const double limit = 100 * kPi / 180;
  ExpectJoint(m, "slider1", mjJNT_SLIDE, 0, 0, false, 0, 0.1);
  ExpectJoint(m, "slider2", mjJNT_SLIDE, 0, 0, false, 0, 0.1);
  ExpectJoint(m, "free_body_rot", mjJNT_HINGE, 0, 0, false, 0, 0.1);
  ExpectJoint(m, "motor1_rot", mjJNT_HINGE, -limit, limit, true, 0, 0.1);
  ExpectJoint(m, "motor2_rot", mjJNT_HINGE, -limit, limit, true, 0, 0.1);
  ASSERT_EQ(m->nu, 2);
  EXPECT_EQ(m->actuator_trnid[0], mj_name2id(m, mjOBJ_JOINT, "motor1_rot"));
  EXPECT_EQ(m->actuator_trnid[2], mj_name2id(m, mjOBJ_JOINT, "motor2_rot"));
  EXPECT_EQ(m->actuator_gear[0], 150.0);
  // torso geom centre at world x = 1.0, the middle segment around the torso frame origin
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  EXPECT_NEAR(d->xipos[3 * mj_name2id(m, mjOBJ_BODY, "torso")], 1.0, 1e-12);
  EXPECT_NEAR(d->xipos[3 * mj_name2id(m, mjOBJ_BODY, "mid")], 0.0, 1e-12);
  EXPECT_NEAR(d->xipos[3 * mj_name2id(m, mjOBJ_BODY, "back")], -1.0, 1e-12);
  EXPECT_EQ(d->ncon, 0);
  mj_deleteData(d);
}

TEST(MujocoModelTest, Hopper) {
  auto model = LoadMujocoModel("hopper.xml");
  const mjModel* m = model.get();
  ExpectBodies(m, {{"torso", 3.665191429, {0.06924593807, 0.06924593807, 0.004450589593}},
                   {"thigh", 4.057890511, {0.09329875683, 0.09329875683, 0.004941463445}},
                   {"leg", 2.781356696, {0.07230254017, 0.07230254017, 0.002182192145}},
                   {"foot", 5.31557477, {0.1035230806, 0.1035230806, 0.009242314259}}},
               15.82001341);
  ExpectCommonOptions(m, 0.002);
  ExpectJoint(m, "rootx", mjJNT_SLIDE, 0, 0, false, 0, 0);
  ExpectJoint(m, "rootz", mjJNT_SLIDE, 0, 0, false, 0, 0);
  ExpectJoint(m, "rooty", mjJNT_HINGE, 0, 0, false, 0, 0);
  ExpectJoint(m, "thigh_joint", mjJNT_HINGE, -150 * kPi / 180, 0, true, 1, 1);
  ExpectJoint(m, "leg_joint", mjJNT_HINGE, -150 * kPi / 180, 0, true, 1, 1);
  ExpectJoint(m, "foot_joint", mjJNT_HINGE, -kPi / 4, kPi / 4, true, 1, 1);
  EXPECT_EQ(m->qpos0[1], 1.25);  // rootz ref
  EXPECT_EQ(m->jnt_axis[3 * mj_name2id(m, mjOBJ_JOINT, "thigh_joint") + 1], -1.0);
  EXPECT_EQ(m->jnt_axis[3 * mj_name2id(m, mjOBJ_JOINT, "rooty") + 1], 1.0);
  for (int u = 0; u < 3; ++u) {
    EXPECT_EQ(m->actuator_gear[6 * u], 200.0);
    EXPECT_EQ(m->actuator_ctrlrange[2 * u], -1.0);
    EXPECT_EQ(m->actuator_ctrlrange[2 * u + 1], 1.0);
  }
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  // world positions at qpos0: foot CoM, joints (hip, knee, ankle)
  const int foot = mj_name2id(m, mjOBJ_BODY, "foot");
  EXPECT_NEAR(d->xipos[3 * foot], 0.065, 1e-12);
  EXPECT_NEAR(d->xipos[3 * foot + 2], 0.1, 1e-12);
  EXPECT_NEAR(d->xanchor[3 * mj_name2id(m, mjOBJ_JOINT, "thigh_joint") + 2], 1.05, 1e-12);
  EXPECT_NEAR(d->xanchor[3 * mj_name2id(m, mjOBJ_JOINT, "leg_joint") + 2], 0.6, 1e-12);
  EXPECT_NEAR(d->xanchor[3 * mj_name2id(m, mjOBJ_JOINT, "foot_joint") + 2], 0.1, 1e-12);
  // the foot starts 0.04 above the floor: no contact; 0.0395 lower it is within the 0.001 margin
  EXPECT_EQ(d->ncon, 0);
  d->qpos[1] = 1.25 - 0.0395;
  mj_forward(m, d);
  ASSERT_GT(d->ncon, 0);
  EXPECT_EQ(d->contact[0].dim, 3);
  EXPECT_EQ(d->contact[0].friction[0], 2.0);
  EXPECT_EQ(d->contact[0].includemargin, 0.001);
  mj_deleteData(d);
}

class ScopedAssetDir {
 public:
  explicit ScopedAssetDir(const std::string& dir) {
    const char* old = std::getenv("THOR_ASSET_DIR");
    had_ = old != nullptr;
    if (had_) old_ = old;
    setenv("THOR_ASSET_DIR", dir.c_str(), 1);
  }
  ~ScopedAssetDir() {
    if (had_)
      setenv("THOR_ASSET_DIR", old_.c_str(), 1);
    else
      unsetenv("THOR_ASSET_DIR");
  }

 private:
  bool had_ = false;
  std::string old_;
};

TEST(MujocoAssetTest, SearchesAnInstallThenTheSourceTree) {
  unsetenv("THOR_ASSET_DIR");
  const std::vector<std::string> dirs = MujocoAssetDirs();
  ASSERT_EQ(dirs.size(), 2u);
  EXPECT_NE(dirs[0].find("share/thor/assets/mujoco"), std::string::npos) << dirs[0];
  EXPECT_EQ(dirs[1], std::string(THOR_SOURCE_DIR) + "/assets/mujoco");
  EXPECT_EQ(FindMujocoAsset("hopper.xml"), std::string(THOR_SOURCE_DIR) + "/assets/mujoco/hopper.xml");
}

TEST(MujocoAssetTest, MissingAndBrokenFilesNameThePath) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("thor_assets_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir / "hopper.xml");
    out << "<mujoco><worldbody><body><geom type=\"capsule\" size=\"0.1\"</body></worldbody></mujoco>";
  }
  ScopedAssetDir scoped(dir.string());
  try {
    LoadMujocoModel("hopper.xml");
    ADD_FAILURE() << "broken file loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "hopper.xml").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("XML"), std::string::npos) << e.what();  // MuJoCo's own message
  }
  try {
    LoadMujocoModel("swimmer.xml");
    ADD_FAILURE() << "missing file loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "swimmer.xml").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("THOR_ASSET_DIR"), std::string::npos) << e.what();
  }
  // a directory holding good copies is used instead of the source tree
  std::filesystem::copy_file(std::string(THOR_SOURCE_DIR) + "/assets/mujoco/swimmer.xml", dir / "swimmer.xml");
  EXPECT_EQ(FindMujocoAsset("swimmer.xml"), (dir / "swimmer.xml").string());
  EXPECT_NE(LoadMujocoModel("swimmer.xml"), nullptr);
  EXPECT_THROW(LoadMujocoModelFile((dir / "none.xml").string()), Error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace thor::envs
