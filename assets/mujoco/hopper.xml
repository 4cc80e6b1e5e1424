<!-- Hopper (Gymnasium Hopper-v4/v5), authored for THOR-cpp from the physical description in
     docs/tasks.md §9, in local coordinates: a planar one-legged robot (torso, thigh, leg, foot)
     on a floor plane. rootx/rootz/rooty give the torso its planar freedom; rootz has ref 1.25, so qpos[1]
     is the torso height. The thigh, leg and foot hinges turn about (0, -1, 0).

     Lengths are the double-precision values of the robot's layout as heights above the floor (torso from
     1.45 down to 1.05, thigh 1.05 to 0.6, leg 0.6 to 0.1, foot at height 0.1 from x = -0.13 to 0.26),
     converted to local frames in double arithmetic: the torso's half-length is (1.45 - 1.05) / 2 =
     0.19999999999999996, the thigh's body offset 1.05 - 1.25 = -0.19999999999999996, its geom centre
     (1.05 + 0.6) / 2 - 1.05 = -0.22500000000000009, its half-length (1.05 - 0.6) / 2 = 0.22500000000000003,
     the leg's body offset 0.35 - 1.05 = -0.70000000000000007. The foot capsule's axis points along -x, as
     a fromto from the toe (x = 0.26) to the heel (x = -0.13) gives: z turned onto -x by 90 degrees about
     -y, quat = (cos 45, 0, -sin 45, 0) with the doubles cos 45 = 0.70710678118654757 and
     sin 45 = 0.70710678118654746 (0.7071 0 -0.7071 0 normalises to equal components instead).
     The digits are kept in full because they matter: the foot lands flat, on both capsule ends at once,
     and the contact solve there turns 1e-16 changes of the geometry into velocity changes of up to 7e-4 (a
     factor of two in the thigh's angular velocity) within one step. With them every physics field of the compiled
     model equals that of Gymnasium's hopper.xml (checked with libmujoco 2.2.2; the golden trajectories in
     tests/envs/mujoco/golden_test.cc come from Gymnasium's file). -->
<mujoco model="hopper">
  <compiler angle="degree" coordinate="local" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="RK4"/>
  <!-- Sized from what the model can use: at most 14 contacts (the floor against each of the four capsules
       and the three capsule pairs that are neither one body nor parent and child, two points each), up
       to 4 rows each (the floor's condim 3, pyramidal cone) and 3 joint limits: 41 constraint rows.
       MuJoCo's defaults (500 constraint rows, 100 contacts) make every mjData 3.2 MB,
       almost all of it the 500 x 500 constraint matrix, which the oracle check's thousands of copies
       hold at once. A full contact or constraint buffer would drop contacts silently, so MujocoEnv aborts
       on MuJoCo's warning; a full stack is MuJoCo's hard error. tests/envs/mujoco/model_sizes_test.cc
       fails when the rows, contacts or stack a model uses come within half of these sizes. -->
  <size njmax="100" nconmax="32" nstack="2000"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom contype="1" conaffinity="1" condim="1" margin="0.001" solimp="0.8 0.8 0.01" solref="0.02 1"
          rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-0.4 0.4"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 0" size="20 20 0.125" conaffinity="1" contype="1" condim="3"
          friction="1 0.005 0.0001" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 1.25">
      <joint name="rootx" type="slide" axis="1 0 0" pos="0 0 -1.25" armature="0" damping="0" stiffness="0"
             limited="false"/>
      <joint name="rootz" type="slide" axis="0 0 1" pos="0 0 -1.25" ref="1.25" armature="0" damping="0"
             stiffness="0" limited="false"/>
      <joint name="rooty" type="hinge" axis="0 1 0" pos="0 0 0" armature="0" damping="0" stiffness="0"
             limited="false"/>
      <geom name="torso_geom" type="capsule" pos="0 0 0" size="0.05 0.19999999999999996" friction="0.9"/>
      <body name="thigh" pos="0 0 -0.19999999999999996">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" pos="0 0 0" range="-150 0"/>
        <geom name="thigh_geom" type="capsule" pos="0 0 -0.22500000000000009" size="0.05 0.22500000000000003"
              friction="0.9"/>
        <body name="leg" pos="0 0 -0.70000000000000007">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" pos="0 0 0.25" range="-150 0"/>
          <geom name="leg_geom" type="capsule" pos="0 0 0" size="0.04 0.25" friction="0.9"/>
          <body name="foot" pos="0.13 0 -0.35">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" pos="-0.13 0 0.1" range="-45 45"/>
            <geom name="foot_geom" type="capsule" pos="-0.065 0 0.1"
                  quat="0.70710678118654757 0 -0.70710678118654746 0" size="0.06 0.195" friction="2.0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="thigh_joint" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="leg_joint" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="foot_joint" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
